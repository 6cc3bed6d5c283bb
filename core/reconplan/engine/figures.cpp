// Summary figures of the engine state, shared by every backend so that they report identically.
#include <algorithm>
#include <cmath>
#include <vector>

#include "reconplan/engine/backend.h"
#include "reconplan/util/error.h"

namespace reconplan {

EngineFigures compute_figures(std::span<const float> h, std::span<const std::uint32_t> counts,
                              const ObjectiveParams& params) {
  if (h.size() != counts.size()) {
    throw Error("compute_figures: " + std::to_string(h.size()) + " values but " + std::to_string(counts.size()) +
                " observation counts (a backend bug)");
  }
  EngineFigures f;
  f.num_samples = h.size();
  if (h.empty()) return f;
  double objective = 0.0, sum_h = 0.0;
  std::size_t unseen = 0, ge_hmax = 0, ge_1 = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    objective += sample_cost(h[i], counts[i], params);
    sum_h += h[i];
    unseen += counts[i] == 0;
    ge_hmax += h[i] >= params.h_max;
    ge_1 += h[i] >= 1.0f;
  }
  const double n = static_cast<double>(h.size());
  f.objective = objective;
  f.num_unseen = unseen;
  f.fraction_unseen = unseen / n;
  f.fraction_h_ge_hmax = ge_hmax / n;
  f.fraction_h_ge_1 = ge_1 / n;
  f.mean_h = sum_h / n;
  std::vector<float> sorted(h.begin(), h.end());
  std::sort(sorted.begin(), sorted.end());
  const double q[5] = {0.05, 0.25, 0.5, 0.75, 0.95};
  for (int k = 0; k < 5; ++k) {
    // Linear interpolation between closest ranks (the common "type 7" quantile).
    const double pos = q[k] * (n - 1.0);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
    const double t = pos - static_cast<double>(lo);
    f.h_quantiles[k] = sorted[lo] * (1.0 - t) + sorted[hi] * t;
  }
  return f;
}

ProgressFigures Backend::progress() const {
  const EngineFigures f = figures();
  return {f.objective, f.num_unseen, f.fraction_h_ge_hmax};
}

nlohmann::json to_json(const EngineFigures& f) {
  nlohmann::json j;
  j["objective"] = f.objective;
  j["num_samples"] = f.num_samples;
  j["num_unseen"] = f.num_unseen;
  j["num_active_views"] = f.num_active_views;
  j["fraction_unseen"] = f.fraction_unseen;
  j["fraction_h_ge_hmax"] = f.fraction_h_ge_hmax;
  j["fraction_h_ge_1"] = f.fraction_h_ge_1;
  j["mean_h"] = f.mean_h;
  j["h_quantiles"] = {{"q05", f.h_quantiles[0]}, {"q25", f.h_quantiles[1]}, {"q50", f.h_quantiles[2]},
                      {"q75", f.h_quantiles[3]}, {"q95", f.h_quantiles[4]}};
  j["num_observation_rays"] = f.num_observation_rays;
  j["observation_bytes"] = f.observation_bytes;
  j["observation_bytes_per_ray"] =
      f.num_observation_rays ? static_cast<double>(f.observation_bytes) / f.num_observation_rays : 0.0;
  return j;
}

}  // namespace reconplan
