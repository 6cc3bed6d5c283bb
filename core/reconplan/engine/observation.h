#pragma once
// Observation rays (paper §4.3): for each sample, the list of views that see it, each stored as
// the direction towards the camera in the sample's local frame (z = surface normal) and the
// distance. Because a sample only counts as observed from the side its normal faces, the local z
// component is positive and need not be stored. x and y are kept as 16-bit fixed point (steps of
// 1/32767): 12 bytes per ray, so that the lists of a city-scale plan stay within memory (issue 3:
// at most 16 B per ray including the lists' slack). The angle error this leaves is at most about
// 2.2e-5 rad / cos θ (θ the observation angle): 0.0013° at nadir, 0.014° at the default 85° limit,
// around a tenth of one pixel's angle of the paper's camera (1.3e-4 rad) at nadir and far below
// the 2.5° orientation resolution everywhere. Every backend stores the same values, so CPU and GPU
// results still agree to float rounding.
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "reconplan/engine/host_device.h"

namespace reconplan {

struct ObservationRay {
  static constexpr float kDirScale = 32767.0f;
  std::int16_t dir_x_fixed;  ///< local-frame unit direction sample → camera, x · 32767
  std::int16_t dir_y_fixed;  ///< y · 32767
  float distance_m;              ///< sample → camera centre
  std::uint32_t view;            ///< id of the observing view

  ObservationRay() = default;  // trivial, so device buffers and shared memory need no constructor
  RECONPLAN_HD ObservationRay(float x, float y, float distance, std::uint32_t view_id)
      : dir_x_fixed(to_fixed(x)), dir_y_fixed(to_fixed(y)), distance_m(distance), view(view_id) {}

  RECONPLAN_HD float dir_x() const { return dir_x_fixed * (1.0f / kDirScale); }
  RECONPLAN_HD float dir_y() const { return dir_y_fixed * (1.0f / kDirScale); }
  RECONPLAN_HD float dir_z() const {
    const float x = dir_x(), y = dir_y();
    const float zz = 1.0f - x * x - y * y;
    return zz > 0.0f ? sqrtf(zz) : 0.0f;
  }

 private:
  RECONPLAN_HD static std::int16_t to_fixed(float v) {
    const float c = v < -1.0f ? -1.0f : (v > 1.0f ? 1.0f : v);
    return static_cast<std::int16_t>(lrintf(c * kDirScale));
  }
};
static_assert(sizeof(ObservationRay) == 12, "observation rays must stay 12 bytes");
static_assert(std::is_trivially_default_constructible_v<ObservationRay>);

/// Per-sample observation lists in one array: sample s owns rays[offset[s] .. offset[s]+count[s]).
/// Backends may leave slack between lists (offset[s+1] - offset[s] >= count[s]) so that rays can be
/// added in place. The same layout is used in host and device memory.
struct ObservationListsView {
  const ObservationRay* rays = nullptr;
  const std::uint32_t* offset = nullptr;
  const std::uint32_t* count = nullptr;
  std::uint32_t num_samples = 0;
};

/// One question to a heuristic: how much would h(sample) grow if `ray` were added to its list?
/// Rays of the list with the same view id as `ray` are skipped (a view never pairs with itself).
struct RayGainQuery {
  std::uint32_t sample;
  ObservationRay ray;
};

/// Local orthonormal frame of a sample normal n: the local x axis is a deterministic function of n
/// so that every backend builds identical frames.
RECONPLAN_HD void local_frame(float nx, float ny, float nz, float* tx, float* bx) {
  // tangent t = normalize(cross(a, n)) with a the world axis least aligned with n; b = cross(n, t)
  float ax = 0.f, ay = 0.f, az = 0.f;
  const float fx = fabsf(nx), fy = fabsf(ny), fz = fabsf(nz);
  if (fx <= fy && fx <= fz) ax = 1.f; else if (fy <= fz) ay = 1.f; else az = 1.f;
  float t0 = add_rn(mul_rn(ay, nz), -mul_rn(az, ny)), t1 = add_rn(mul_rn(az, nx), -mul_rn(ax, nz)),
        t2 = add_rn(mul_rn(ax, ny), -mul_rn(ay, nx));
  const float inv = 1.0f / sqrtf(dot3_rn(t0, t1, t2, t0, t1, t2));
  t0 = mul_rn(t0, inv); t1 = mul_rn(t1, inv); t2 = mul_rn(t2, inv);
  tx[0] = t0; tx[1] = t1; tx[2] = t2;
  bx[0] = add_rn(mul_rn(ny, t2), -mul_rn(nz, t1));
  bx[1] = add_rn(mul_rn(nz, t0), -mul_rn(nx, t2));
  bx[2] = add_rn(mul_rn(nx, t1), -mul_rn(ny, t0));
}

/// The observation ray of a sample (position p, unit normal n) seen from camera centre c.
RECONPLAN_HD ObservationRay make_observation_ray(const float p[3], const float n[3], const float c[3],
                                                 std::uint32_t view) {
  float d0 = add_rn(c[0], -p[0]), d1 = add_rn(c[1], -p[1]), d2 = add_rn(c[2], -p[2]);
  const float dist = sqrtf(dot3_rn(d0, d1, d2, d0, d1, d2));
  const float inv = dist > 0.f ? 1.0f / dist : 0.f;
  d0 = mul_rn(d0, inv); d1 = mul_rn(d1, inv); d2 = mul_rn(d2, inv);
  float t[3], b[3];
  local_frame(n[0], n[1], n[2], t, b);
  return ObservationRay(dot3_rn(d0, d1, d2, t[0], t[1], t[2]), dot3_rn(d0, d1, d2, b[0], b[1], b[2]), dist, view);
}

}  // namespace reconplan
