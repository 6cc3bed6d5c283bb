#pragma once
// The objective of Eq. 7, per sample. Read literally, Eq. 7 charges an unseen sample λ and a
// sample seen once (h = 0) h_max², so a first observation would *raise* O and the λ term would
// discourage exploration, the opposite of its stated purpose. We therefore sum the clamped
// deficit over all samples (an unseen sample has h = 0) and add λ for each unseen one:
//   O = λ·|U| + Σ_{s∈S} max(h_max − h(s), 0)²
// Every first observation lowers O by λ; for samples in S \ U this equals Eq. 7. The original
// research code behaves the same way (it charges an unseen sample (h_max + 1)²). See
// docs/algorithms.md.
#include "reconplan/engine/host_device.h"

namespace reconplan {

struct ObjectiveParams {
  float h_max = 3.0f;    ///< target reconstructability
  float lambda = 1.0f;   ///< extra cost of an unseen sample
};

/// Cost of one sample with reconstructability h, observed by `num_observations` views.
RECONPLAN_HD float sample_cost(float h, unsigned num_observations, ObjectiveParams p) {
  const float deficit = h < p.h_max ? p.h_max - h : 0.0f;
  return deficit * deficit + (num_observations == 0 ? p.lambda : 0.0f);
}

/// h of a sample after one ray joined (signed_delta = +Δh) or left (−Δh) its list, given the
/// list's new length: the ray's pair terms are added or taken away, and a list of fewer than two
/// rays has no pairs (exactly 0, whatever rounding accumulated). Every backend updates h and
/// evaluates moving views with this one function, so a move evaluated in place and the same move
/// made by deactivation give bit-identical h.
RECONPLAN_HD float h_after_change(float h, float signed_delta, unsigned count_after) {
  if (count_after < 2) return 0.0f;
  const float v = h + signed_delta;
  return v > 0.0f ? v : 0.0f;
}

/// A sample's h and observation count as they would be without one of the views that see it, whose
/// ray contributes `view_delta_h` (its pair terms): what deactivating the view leaves. Candidates
/// that replace a moving view are scored against this state.
struct SampleState {
  float h;
  unsigned count;
};
RECONPLAN_HD SampleState state_without_view(float h, unsigned count, float view_delta_h) {
  return {h_after_change(h, -1.0f * view_delta_h, count - 1), count - 1};
}

/// The gain (−ΔO, > 0 is better) of one sample when a candidate's ray joins its list: its cost
/// before minus its cost with the ray's pair terms `delta_h` added (the orientation search sums
/// these over the samples in a frustum).
RECONPLAN_HD float addition_gain(float h, unsigned count, float delta_h, ObjectiveParams p) {
  return sample_cost(h, count, p) - sample_cost(h + delta_h, count + 1, p);
}

/// ΔO of one sample (≥ 0 for a useful view) when a view's ray, with pair terms `delta_h`, leaves
/// its list of `count` rays: removal_delta sums these over the view's samples.
RECONPLAN_HD double removal_change(float h, unsigned count, float delta_h, ObjectiveParams p) {
  const float v = h - delta_h;
  const float after = v > 0.0f ? v : 0.0f;
  return double(sample_cost(after, count - 1, p)) - double(sample_cost(h, count, p));
}

}  // namespace reconplan
