#pragma once
// The per-sample visibility rules on the device, in one place and in the same float operations
// as the cpu backend (cpu_backend.cpp, gather_visible): v(s, V) holds when |p − c|² <= d_max², the
// sample faces the camera (−n·(p − c) > cos(max_observation_angle)·|p − c|), the direction lies in
// the frustum reduced by the FOV margin (or, for the orientation search, in the elevation band
// that some frustum within the pitch range can contain), and the segment from the camera towards
// the sample, stopping ray_epsilon_m short of it, is unoccluded.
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

/// Everything of v(s, V) but occlusion. `dist` receives |p − c|.
__device__ __forceinline__ bool sample_passes_filter(std::uint32_t s, const float4 p, const float4 n,
                                                     const DeviceCandidate& c, const VisibilityRules& rules,
                                                     float& dist) {
  if (c.only_open && !(__ldg(rules.h + s) < rules.h_max) &&
      !(c.moving_view != kCandidateViewId && rules.opened_by_moving && rules.opened_by_moving[s] &&
        find_view_ray(rules.lists, s, c.moving_view) >= 0)) {
    return false;  // saturated, and stays so without the moving view (if any)
  }
  const float vx = __fsub_rn(p.x, c.position[0]), vy = __fsub_rn(p.y, c.position[1]),
              vz = __fsub_rn(p.z, c.position[2]);
  const float d2 = __fadd_rn(__fadd_rn(__fmul_rn(vx, vx), __fmul_rn(vy, vy)), __fmul_rn(vz, vz));
  if (d2 > rules.max_distance_m * rules.max_distance_m || d2 <= 0.0f) return false;
  dist = sqrtf(d2);
  if (-(n.x * vx + n.y * vy + n.z * vz) <= rules.cos_max_angle * dist) return false;
  if (c.use_frustum) {
    float x, y, z;
    c.rotation.apply(vx, vy, vz, &x, &y, &z);
    if (!in_frustum(x, y, z, rules.frustum)) return false;
  } else if (vz < c.min_uz * dist || vz > c.max_uz * dist) {
    return false;
  }
  return true;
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
  r.t_max = dist > rules.ray_epsilon_m ? 1.0f - rules.ray_epsilon_m / dist : 0.0f;
  return r;
}

}  // namespace reconplan::cuda
