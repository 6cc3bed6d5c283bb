#pragma once
// A test fixture implementing the Backend interface with a known, cheap function, so that the
// scheduler can be tested without ray casting:
//   - a view at p sees sample s iff |p − x_s| ≤ d_max and p lies on the side the normal faces;
//   - h(s) = Σ_{i<j seeing s} scale · w_i · w_j with w = 1 − d/d_max (pairwise, like Eq. 6);
//   - O = Σ sample_cost(h, count) (engine/objective.h), ΔO exact by recomputation (for a
//     candidate with a moving view, against the state without that view).
// The orientation does not matter in this model; a searched orientation is nadir. The view table and
// the argument checks are BackendBase's, as in every backend.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "reconplan/engine/backend_base.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/geometry/samples.h"
#include "reconplan/optimize/rng_streams.h"
#include "reconplan/util/error.h"

namespace reconplan::test {

class AnalyticBackend final : public BackendBase {
 public:
  /// Ready for views at once: the samples and d_max are given, no scene is needed.
  AnalyticBackend(SampleSet samples, double d_max, double scale = 6.0, ObjectiveParams params = {})
      : samples_(std::move(samples)), d_max_(d_max), scale_(scale), params_(params) {
    accept_calls_without_setup();
  }
  /// Takes its samples, d_max and objective from the scene given to setup(), as a plugin does; pairs
  /// weigh less (scale 0.5) so that a few views do not saturate every sample they see.
  AnalyticBackend() : scale_(0.5) {}

  /// Samples on a regular grid of the plane z = 0 (normals up), spacing `step`, in [0, size]².
  static SampleSet ground_grid(double size, double step) {
    SampleSet s;
    for (double y = 0.5 * step; y < size; y += step)
      for (double x = 0.5 * step; x < size; x += step) {
        s.positions.emplace_back(float(x), float(y), 0.0f);
        s.normals.emplace_back(0.0f, 0.0f, 1.0f);
        s.areas.push_back(float(step * step));
        s.triangles.push_back(0);
      }
    return s;
  }

  /// Emulates a backend that sums in floating point: O carries noise of up to ±amplitude that
  /// changes with every change of the state plus an error that grows by `drift` with each change
  /// (incremental sums accumulate it), and every ΔO carries noise of up to ±amplitude.
  void set_rounding_noise(double amplitude, double drift) {
    noise_ = amplitude;
    drift_ = drift;
  }
  /// How often set_views rebuilt the views (a full rebuild on a real backend).
  std::size_t set_views_calls() const { return set_views_calls_; }
  /// O without the emulated noise.
  double exact_objective() const {
    refresh();
    return objective_;
  }

  BackendSpecs specs() const override { return {"analytic", false, false}; }
  std::string description() const override { return "analytic test backend"; }

  double objective() const override {
    return exact_objective() + noise(changes_) + drift_ * static_cast<double>(changes_);
  }
  EngineFigures figures() const override {
    refresh();
    EngineFigures f = compute_figures(sample_values(), observation_counts(), params_);
    for (std::uint32_t v = 0; v < num_views(); ++v) f.num_active_views += is_active(v);
    return f;
  }
  std::vector<float> sample_values() const override {
    refresh();
    return std::vector<float>(h_.begin(), h_.end());
  }
  std::vector<std::uint32_t> observation_counts() const override {
    refresh();
    return count_;
  }
  std::vector<std::uint32_t> visible_samples(const ViewPose& pose) override {
    std::vector<std::uint32_t> out;
    for (std::size_t s = 0; s < samples_.size(); ++s)
      if (weight(pose.position, s) > 0.0) out.push_back(std::uint32_t(s));
    return out;
  }
  void intersect(std::span<const Ray>, std::span<Hit> hits) const override {
    for (Hit& h : hits) h = Hit{};
  }

  const SampleSet& samples() const { return samples_; }
  std::uint64_t batches() const { return batches_; }
  /// Candidates evaluated with an orientation search (search_orientation = true).
  std::uint64_t searched_queries() const { return searched_queries_; }

 private:
  void prepare_scene(const EngineScene& scene) override {
    samples_ = *scene.samples;
    d_max_ = scene.heuristic->max_distance_m();
    params_ = scene.options.objective;
  }
  // The state is recomputed from the view table on demand: every change only marks it stale.
  void rebuild_views(std::size_t) override {
    ++set_views_calls_;
    mark_changed();
  }
  void activate_rays(std::span<const std::uint32_t>) override { mark_changed(); }
  void deactivate_rays(std::span<const std::uint32_t>) override { mark_changed(); }

  void evaluate(std::span<const CandidateQuery> queries, std::span<CandidateResult> results) override {
    refresh();
    ++batches_;
    for (std::size_t k = 0; k < queries.size(); ++k) {
      const CandidateQuery& q = queries[k];
      CandidateResult& r = results[k];
      searched_queries_ += q.search_orientation ? 1 : 0;
      r.pose.position = q.position;
      r.pose.yaw_deg = q.search_orientation ? 0.0 : q.yaw_deg;
      r.pose.pitch_deg = q.search_orientation ? -90.0 : q.pitch_deg;
      const bool moving = q.moving_view != kNoView;
      double delta = 0.0;
      std::uint32_t visible = 0;
      for (std::size_t s = 0; s < samples_.size(); ++s) {
        const double w_new = weight(q.position, s);
        if (w_new <= 0.0) continue;
        ++visible;
        // The state without the moving view: its pair terms and its weight leave the sample.
        const double w_old = moving ? weight(view(q.moving_view).position, s) : 0.0;
        const double sum_w = sum_w_[s] - w_old;
        const double h = h_[s] - scale_ * w_old * sum_w;
        const unsigned n = count_[s] - (w_old > 0.0 ? 1u : 0u);
        const double extra = scale_ * w_new * sum_w;
        delta += sample_cost(float(h + extra), n + 1, params_) - sample_cost(float(h), n, params_);
      }
      r.delta_objective = delta + noise(batches_ * 7919 + k);
      r.visible_samples = visible;
    }
  }

  double view_removal_delta(std::uint32_t id) override {
    const double with = objective();
    excluded_ = id;  // as deactivating it (and the emulated noise moves as with a change)
    mark_changed();
    const double without = objective();
    excluded_ = kNoView;
    mark_changed();
    return without - with;
  }

  double weight(const Vec3d& p, std::size_t s) const {
    const Vec3d x = samples_.positions[s].cast<double>();
    const Vec3d n = samples_.normals[s].cast<double>();
    if ((p - x).dot(n) <= 0.0) return 0.0;
    const double d = (p - x).norm();
    return d < d_max_ ? 1.0 - d / d_max_ : 0.0;
  }
  void mark_changed() {
    dirty_ = true;
    ++changes_;
  }
  /// A deterministic value in [−noise_, noise_] for `key`.
  double noise(std::uint64_t key) const {
    if (noise_ == 0.0) return 0.0;
    return noise_ * (2.0 * static_cast<double>(mix_bits(key) >> 11) * 0x1.0p-53 - 1.0);
  }
  /// Recomputes h, Σw, counts and O from the active views after a change.
  void refresh() const {
    if (!dirty_) return;
    const std::size_t n = samples_.size();
    h_.assign(n, 0.0f);
    sum_w_.assign(n, 0.0);
    count_.assign(n, 0u);
    std::vector<double> h(n, 0.0);
    for (std::uint32_t v = 0; v < num_views(); ++v) {
      if (!is_active(v) || v == excluded_) continue;
      const Vec3d position = view(v).position;
      for (std::size_t s = 0; s < n; ++s) {
        const double w = weight(position, s);
        if (w <= 0.0) continue;
        h[s] += scale_ * w * sum_w_[s];
        sum_w_[s] += w;
        ++count_[s];
      }
    }
    objective_ = 0.0;
    for (std::size_t s = 0; s < n; ++s) {
      h_[s] = float(h[s]);
      objective_ += sample_cost(h_[s], count_[s], params_);
    }
    dirty_ = false;
  }

  SampleSet samples_;
  double d_max_ = 0.0;
  double scale_ = 6.0;
  ObjectiveParams params_;
  std::uint32_t excluded_ = kNoView;  ///< a view left out of refresh() (removal_delta)
  std::uint64_t batches_ = 0;
  std::uint64_t searched_queries_ = 0;
  mutable bool dirty_ = true;
  std::uint64_t changes_ = 0;
  double noise_ = 0.0;
  std::size_t set_views_calls_ = 0;
  double drift_ = 0.0;
  mutable std::vector<float> h_;
  mutable std::vector<double> sum_w_;
  mutable std::vector<std::uint32_t> count_;
  mutable double objective_ = 0.0;
};

}  // namespace reconplan::test
