#pragma once
// The parallax weighting of Furukawa et al. 2010 in place of Smith et al.'s w1·w3, so that an
// ablation changes only the parallax model (Smith et al. 2018, Fig. 4):
//   c(s, V1, V2) = w_F(α) · w2(d) · cos θ
//   w_F(α) = exp(−(α − α0)² / (2 σ²)),  σ = σ_low for α ≤ α0, σ = σ_high for α > α0
// with α0 = 20°, σ_low = 5°, σ_high = 15°: the angle weighting CMVS uses to score image pairs.
// Source: Y. Furukawa, B. Curless, S. M. Seitz, R. Szeliski, "Towards Internet-scale multi-view
// stereo", CVPR 2010 (Sec. 3, the pairwise triangulation-angle term). w2 and cos θ are those of
// Smith et al. (Eq. 4 and Eq. 2).
#include "reconplan/engine/heuristic_loops.h"

namespace reconplan::furukawa2010 {

struct Params {
  float peak_rad = 0.34906585f;          ///< α0 = 20°
  float inv_two_sigma_low_sq = 0.0f;     ///< 1 / (2 σ_low²), σ_low = 5° (set by make_params)
  float inv_two_sigma_high_sq = 0.0f;    ///< 1 / (2 σ_high²), σ_high = 15°
  float inv_max_distance = 1.0f / 50.0f; ///< 1/d_max in 1/m
};

/// Params from angles in radians and d_max in metres.
inline Params make_params(float peak_rad, float sigma_low_rad, float sigma_high_rad, float max_distance_m) {
  Params p;
  p.peak_rad = peak_rad;
  p.inv_two_sigma_low_sq = 1.0f / (2.0f * sigma_low_rad * sigma_low_rad);
  p.inv_two_sigma_high_sq = 1.0f / (2.0f * sigma_high_rad * sigma_high_rad);
  p.inv_max_distance = 1.0f / max_distance_m;
  return p;
}

RECONPLAN_HD float parallax_weight(float alpha_rad, const Params& p) {
  const float x = alpha_rad - p.peak_rad;
  return expf(-x * x * (x <= 0.0f ? p.inv_two_sigma_low_sq : p.inv_two_sigma_high_sq));
}

RECONPLAN_HD float contribution(float alpha_rad, float max_distance_m, float cos_theta, const Params& p) {
  const float wd = distance_weight(max_distance_m, p.inv_max_distance);
  if (wd <= 0.0f) return 0.0f;
  return parallax_weight(alpha_rad, p) * wd * cos_theta;
}

struct Pair {
  Params params;
  RECONPLAN_HD float operator()(const ObservationRay& a, const ObservationRay& b) const {
    if ((a.distance_m > b.distance_m ? a.distance_m : b.distance_m) * params.inv_max_distance >= 1.0f) return 0.0f;
    const PairGeometry g = pair_geometry(a, b);
    return contribution(g.parallax_rad, g.max_distance_m, g.cos_theta, params);
  }
};

}  // namespace reconplan::furukawa2010
