#pragma once
// Plain structures shared by the host side of the cuda backend and its kernels. Host code can
// include this without CUDA (float4 and friends come from the CUDA headers only in .cu files, so
// the device arrays are typed here as float pointers with the layout documented).
#include <cstdint>

#include "reconplan/engine/frustum.h"
#include "reconplan/engine/objective.h"
#include "reconplan/engine/observation.h"
#include "reconplan/engine/visibility_rule.h"

namespace reconplan::cuda {

/// What the visibility kernels need of the per-sample rule (engine/visibility_rule.h).
struct VisibilityRules {
  VisibilityLimits limits;           ///< d_max, the facing angle, the frustum reduced by fov_margin_deg
  float ray_epsilon_m = 0.02f;       ///< occlusion segments camera → sample stop this short of it
  const float* h = nullptr;          ///< per-sample h (internal order), for `only_open` candidates
  float h_max = 3.0f;
  ObservationListsView lists{};      ///< the observation lists (device), for moving views
  /// Per sample: 1 if it is saturated but would be open without one of the call's moving views
  /// (only those samples of a moving view need its list scanned); null when there are none.
  const std::uint8_t* opened_by_moving = nullptr;
  /// Per cluster: 0 if no sample of it can pass the `only_open` filter (all saturated, none
  /// opened by a moving view), so that `only_open` candidates skip it whole; null: all may.
  const std::uint8_t* open_clusters = nullptr;
};

/// View id of the rays of a candidate that is not (yet) a view: pairs with every ray of a list.
constexpr std::uint32_t kCandidateViewId = 0xffffffffu;

/// A camera position to test: against its frustum, or (orientation search) against the band of
/// directions that some frustum within the gimbal's pitch range can contain.
struct DeviceCandidate {
  float position[3];
  std::uint32_t view_id;       ///< written into the observation rays (kCandidateViewId for candidates)
  std::uint32_t only_open;     ///< 1: skip samples with h >= h_max (their gain is 0 whatever happens)
  std::uint32_t moving_view = kCandidateViewId;  ///< the active view the candidate replaces (kCandidateViewId: none):
                               ///< its samples stay (without it they may be open), and each visible
                               ///< sample's ray of that view is reported for the removal terms
  ViewRegion region;            ///< a frustum, or the orientation search's elevation band
};

/// A (candidate, cluster) pair that passed the box culling; processed by one warp.
struct WorkItem {
  std::uint32_t candidate;
  std::uint32_t cluster;
};

/// Device arrays of the samples in internal (Morton) order and of their clusters. position and
/// normal hold 4 floats per sample (w unused); cluster_lo / cluster_hi hold 4 floats per cluster,
/// with the first sample (lo.w) and the count (hi.w) stored as uint32 bits.
struct DeviceSampleView {
  const float* position = nullptr;
  const float* normal = nullptr;
  std::uint32_t num_samples = 0;
  const float* cluster_lo = nullptr;
  const float* cluster_hi = nullptr;
  std::uint32_t num_clusters = 0;
};

/// ΔO sums are accumulated in 64-bit fixed point (integer addition is associative, so results do
/// not depend on the order in which threads add): 2^-32 resolution, range ±2·10^9.
constexpr double kFixedPointScale = 4294967296.0;

}  // namespace reconplan::cuda
