#pragma once
// The visibility rule v(s, V) of §4.3, written once for every backend: the cpu backend's loops and
// the cuda backend's kernels call these functions, and only the occlusion test (Embree or the
// device BVH) is theirs. A sample is visible from camera centre c when
//   - it lies within d_max: 0 < |p − c|² <= d_max²,
//   - it faces the camera: −n·(p − c) > cos(max_observation_angle)·|p − c|,
//   - its direction lies in the query's region: the frustum reduced by the FOV margin, or, for the
//     orientation search, the band of elevations that some frustum within the pitch range can hold,
//   - and the segment from c towards p, stopping ray_epsilon_m short of p (so that the sample's own
//     surface does not occlude it), is unoccluded.
#include <cstdint>

#include "reconplan/engine/frustum.h"
#include "reconplan/engine/host_device.h"

namespace reconplan {

/// The scene-wide limits of visibility (fixed at setup).
struct VisibilityLimits {
  float max_distance_m = 50.0f;   ///< d_max of the heuristic
  float cos_max_angle = 0.0872f;  ///< cos(max_observation_angle_deg)
  FrustumShape frustum;           ///< reduced by fov_margin_deg
};

/// The directions a query accepts.
struct ViewRegion {
  std::uint32_t use_frustum = 1;  ///< 1: the frustum of `rotation`; 0: the elevation band
  float min_uz = -1.0f, max_uz = 1.0f;  ///< band of z of the unit direction camera → sample
  CameraRotation rotation{};
};

/// Everything of v(s, V) but occlusion, for v = p − c (camera → sample) and the sample's unit
/// normal n. On success `dist` receives |p − c|.
RECONPLAN_HD bool passes_visibility_tests(float vx, float vy, float vz, float nx, float ny, float nz,
                                          const VisibilityLimits& limits, const ViewRegion& region, float& dist) {
  const float d2 = dot3_rn(vx, vy, vz, vx, vy, vz);
  if (d2 > limits.max_distance_m * limits.max_distance_m || d2 <= 0.0f) return false;
  dist = sqrtf(d2);
  if (-(nx * vx + ny * vy + nz * vz) <= limits.cos_max_angle * dist) return false;
  if (region.use_frustum) {
    float x, y, z;
    region.rotation.apply(vx, vy, vz, &x, &y, &z);
    return in_frustum(x, y, z, limits.frustum);
  }
  return !(vz < region.min_uz * dist || vz > region.max_uz * dist);
}

/// The end of the occlusion segment from the camera towards a sample at distance `dist`, in units
/// of the camera → sample vector: ray_epsilon_m short of the sample (0 if it is closer than that).
RECONPLAN_HD float occlusion_segment_end(float dist, float ray_epsilon_m) {
  return dist > ray_epsilon_m ? 1.0f - ray_epsilon_m / dist : 0.0f;
}

/// A sample below h_max can still gain from another view; one at h_max or above never does, so
/// candidate queries skip it (unless the view a candidate replaces is what keeps it there).
RECONPLAN_HD bool sample_is_open(float h, float h_max) { return h < h_max; }

/// The band of directions (z of the unit direction camera → sample) that some frustum with the
/// given half diagonal can contain while its pitch lies in [min_pitch_deg, max_pitch_deg]: the
/// orientation search's region.
inline ViewRegion elevation_band(double min_pitch_deg, double max_pitch_deg, double half_diagonal_rad) {
  constexpr double kPi = 3.14159265358979323846, kDeg = kPi / 180.0;
  const double lo = min_pitch_deg * kDeg - half_diagonal_rad, hi = max_pitch_deg * kDeg + half_diagonal_rad;
  ViewRegion band;
  band.use_frustum = 0;
  band.min_uz = lo <= -kPi / 2 ? -1.0f : static_cast<float>(std::sin(lo));
  band.max_uz = hi >= kPi / 2 ? 1.0f : static_cast<float>(std::sin(hi));
  return band;
}

/// The region of a view's frustum.
inline ViewRegion frustum_region(const ViewPose& pose) {
  ViewRegion r;
  r.use_frustum = 1;
  r.rotation = camera_rotation(pose);
  return r;
}

}  // namespace reconplan
