#pragma once
// The visibility kernels' per-sample test: the shared rule of engine/visibility_rule.h (the cpu
// backend calls the same functions), on the device's sample and observation-list layout.
#include "bvh_traversal.cuh"
#include "kernel_types.h"

namespace reconplan::cuda {

__device__ __forceinline__ float4 load_float4(const float* base, std::uint32_t index) {
  return __ldg(reinterpret_cast<const float4*>(base) + index);
}

/// Position of `view`'s ray in the observation list of sample s, or -1.
__device__ __forceinline__ int find_view_ray(const ObservationListsView& lists, std::uint32_t s, std::uint32_t view) {
  const ObservationRay* r = lists.rays + lists.offset[s];
  for (std::uint32_t k = 0, n = lists.count[s]; k < n; ++k) {
    if (r[k].view == view) return static_cast<int>(k);
  }
  return -1;
}

/// Everything of v(s, V) but occlusion (engine/visibility_rule.h), plus the open-sample rule of
/// `only_open` candidates. `dist` receives |p − c|.
__device__ __forceinline__ bool sample_passes_filter(std::uint32_t s, const float4 p, const float4 n,
                                                     const DeviceCandidate& c, const VisibilityRules& rules,
                                                     float& dist) {
  if (c.only_open && !sample_is_open(__ldg(rules.h + s), rules.h_max) &&
      !(c.moving_view != kCandidateViewId && rules.opened_by_moving && rules.opened_by_moving[s] &&
        find_view_ray(rules.lists, s, c.moving_view) >= 0)) {
    return false;  // saturated, and stays so without the moving view (if any)
  }
  return passes_visibility_tests(sub_rn(p.x, c.position[0]), sub_rn(p.y, c.position[1]), sub_rn(p.z, c.position[2]),
                                 n.x, n.y, n.z, rules.limits, c.region, dist);
}

/// The occlusion segment: from the camera centre towards the sample, ending ray_epsilon_m short
/// of it (t in units of the camera → sample vector).
__device__ __forceinline__ TraversalRay occlusion_segment(const float4 p, float dist, const DeviceCandidate& c,
                                                          const VisibilityRules& rules) {
  TraversalRay r;
  r.ox = c.position[0];
  r.oy = c.position[1];
  r.oz = c.position[2];
  r.dx = p.x - c.position[0];
  r.dy = p.y - c.position[1];
  r.dz = p.z - c.position[2];
  r.t_min = 0.0f;
  r.t_max = occlusion_segment_end(dist, rules.ray_epsilon_m);
  return r;
}

}  // namespace reconplan::cuda
