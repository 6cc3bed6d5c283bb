#pragma once
// The two loops every pairwise heuristic needs, written once for host and device and templated on
// the heuristic's pair function (a callable `float pair(const ObservationRay&, const ObservationRay&)`
// marked RECONPLAN_HD). A heuristic is then only its pair function and its parameters:
//   - list_value: h(s) = Σ_{i<j} c(r_i, r_j) over one sample's observation list (Eq. 6);
//   - ray_gain:   Δh(s) = Σ_{r ∈ list, r.view ≠ new.view} c(new, r), the growth of h(s) if `new`
//                 joined the list (a view never pairs with itself).
#include <cstdint>

#include "reconplan/engine/host_device.h"
#include "reconplan/engine/observation.h"

namespace reconplan {

template <class Pair>
RECONPLAN_HD float list_value(const ObservationRay* rays, std::uint32_t count, const Pair& pair) {
  float h = 0.0f;
  for (std::uint32_t i = 0; i < count; ++i) {
    for (std::uint32_t j = i + 1; j < count; ++j) h += pair(rays[i], rays[j]);
  }
  return h;
}

template <class Pair>
RECONPLAN_HD float ray_gain(const ObservationRay* rays, std::uint32_t count, const ObservationRay& added,
                            const Pair& pair) {
  float gain = 0.0f;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (rays[i].view != added.view) gain += pair(added, rays[i]);
  }
  return gain;
}

/// The geometric inputs of a pair of observation rays (paper Fig. 3), shared by heuristics that
/// differ only in how they weight them.
struct PairGeometry {
  float parallax_rad;    ///< α: angle between the two directions towards the cameras
  float cos_theta;       ///< cos θ of the shallower observation angle = min of the local z's
  float max_distance_m;  ///< d: the larger of the two distances
};

RECONPLAN_HD PairGeometry pair_geometry(const ObservationRay& a, const ObservationRay& b) {
  const float az = a.dir_z(), bz = b.dir_z();
  float c = a.dir_x() * b.dir_x() + a.dir_y() * b.dir_y() + az * bz;
  c = c > 1.0f ? 1.0f : (c < -1.0f ? -1.0f : c);
  PairGeometry g;
  g.parallax_rad = acosf(c);
  g.cos_theta = az < bz ? az : bz;
  g.max_distance_m = a.distance_m > b.distance_m ? a.distance_m : b.distance_m;
  return g;
}

/// w2(d) = 1 − min(d / d_max, 1) (paper Eq. 4), given 1/d_max.
RECONPLAN_HD float distance_weight(float distance_m, float inv_max_distance) {
  const float t = distance_m * inv_max_distance;
  return t < 1.0f ? 1.0f - t : 0.0f;
}

}  // namespace reconplan
