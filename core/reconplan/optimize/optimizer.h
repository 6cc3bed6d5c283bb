#pragma once
// The optimizer plugin kind: moves (or places) views to lower the objective, inside the airspace.
// Shaped as OMPL's planners: setup() with the problem, solve(termination), clear().
// Baselines that place views without optimizing (nadir grid, oblique grid, greedy next best view)
// are optimizers too, so every comparison is a change of config.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/airspace/airspace.h"
#include "reconplan/camera/camera.h"
#include "reconplan/camera/view_pose.h"
#include "reconplan/engine/backend.h"
#include "reconplan/geometry/samples.h"
#include "reconplan/util/termination.h"

namespace reconplan {

struct OptimizationProblem {
  Backend* backend = nullptr;               ///< the engine; views are set by the optimizer
  const Airspace* airspace = nullptr;
  Camera camera;
  double max_view_distance_m = 0.0;         ///< the heuristic's d_max (independence radius / 2)
  std::vector<ViewPose> initial_views;      ///< the initial network (inside the airspace)
  Box3d scene_bounds;                       ///< bounds of the proxy
  /// Optional: the engine's samples (same order as Backend::sample_values). Optimizers that add
  /// views (view count adaptation) place candidates in front of deficient samples; without them
  /// they sample the airspace uniformly.
  const SampleSet* samples = nullptr;
  std::uint64_t seed = 1;
  int threads = 0;                          ///< 0 = hardware
};

struct IterationRecord {
  std::uint64_t iteration = 0;
  double elapsed_s = 0.0;
  double objective = 0.0;
  std::size_t num_unseen = 0;
  double fraction_h_ge_hmax = 0.0;
};

struct OptimizationResult {
  std::vector<ViewPose> views;              ///< final views, every one inside the airspace
  std::uint64_t iterations = 0;
  std::uint64_t candidate_evaluations = 0;
  std::string termination_reason;           ///< e.g. "converged", "max_iterations", "time_limit"
  std::vector<IterationRecord> history;
  nlohmann::json details = nlohmann::json::object();
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual void setup(const OptimizationProblem& problem) = 0;
  virtual OptimizationResult solve(const Termination& termination) = 0;
  virtual void clear() {}
};

}  // namespace reconplan
