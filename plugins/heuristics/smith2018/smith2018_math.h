#pragma once
// The pairwise view contribution of Smith et al. 2018 (Eq. 2-5), for host and device:
//   c(s, V1, V2) = w1(α) · w2(d) · w3(α) · cos θ
//   w1(α) = 1 / (1 + exp(−k1 (α − α1)))        triangulation error falls with parallax (Eq. 3)
//   w2(d) = 1 − min(d / d_max, 1)              closer views resolve more detail (Eq. 4)
//   w3(α) = 1 − 1 / (1 + exp(−k3 (α − α3)))    matchability falls with parallax (Eq. 5)
// α: parallax angle between the directions to the two cameras, θ: the shallower of the two
// observation angles (cos θ = min of the local z components), d: the larger distance.
#include "reconplan/engine/heuristic_loops.h"

namespace reconplan::smith2018 {

struct Params {
  float k1 = 32.0f;                      ///< 1/rad
  float alpha1_rad = 0.19634954f;        ///< π/16
  float k3 = 8.0f;                       ///< 1/rad
  float alpha3_rad = 0.78539816f;        ///< π/4
  float inv_max_distance = 1.0f / 50.0f; ///< 1/d_max in 1/m
};

RECONPLAN_HD float logistic(float k, float x0, float x) { return 1.0f / (1.0f + expf(-k * (x - x0))); }
RECONPLAN_HD float w1(float alpha_rad, const Params& p) { return logistic(p.k1, p.alpha1_rad, alpha_rad); }
RECONPLAN_HD float w3(float alpha_rad, const Params& p) { return 1.0f - logistic(p.k3, p.alpha3_rad, alpha_rad); }
RECONPLAN_HD float w2(float distance_m, const Params& p) { return distance_weight(distance_m, p.inv_max_distance); }

/// c from the pair geometry (exposed for tests at chosen α, d, θ).
RECONPLAN_HD float contribution(float alpha_rad, float max_distance_m, float cos_theta, const Params& p) {
  const float wd = w2(max_distance_m, p);
  if (wd <= 0.0f) return 0.0f;
  // w1 · w3 = 1/(1 + exp(−k1 (α − α1))) · 1/(1 + exp(k3 (α − α3))): one division instead of
  // three; an overflowing exponential gives the right limit 0.
  const float e1 = expf(-p.k1 * (alpha_rad - p.alpha1_rad));
  const float e3 = expf(p.k3 * (alpha_rad - p.alpha3_rad));
  return wd * cos_theta / ((1.0f + e1) * (1.0f + e3));
}

/// The pair function handed to the shared loops.
struct Pair {
  Params params;
  RECONPLAN_HD float operator()(const ObservationRay& a, const ObservationRay& b) const {
    if ((a.distance_m > b.distance_m ? a.distance_m : b.distance_m) * params.inv_max_distance >= 1.0f) return 0.0f;
    const PairGeometry g = pair_geometry(a, b);
    return contribution(g.parallax_rad, g.max_distance_m, g.cos_theta, params);
  }
};

}  // namespace reconplan::smith2018
