// Optimizer plugin `oblique_grid` (baseline, paper Fig. 11): N views, 20 % nadir and 20 % pitched
// 45° towards each of north, east, south and west, each group a regular grid over the proxy's
// footprint at a fixed altitude; nothing is optimized. N defaults to the initial network's count so
// that methods are compared at equal view count.
//
// | parameter  | type | default | meaning                                                   |
// |------------|------|---------|-----------------------------------------------------------|
// | count      | int  | 0       | views to place; 0 = as many as the initial network has   |
// | altitude_m | real | 25      | above the proxy's ground                                  |
#include <chrono>

#include "reconplan/planning/baseline_placement.h"
#include "reconplan/plugin/plugin.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

class ObliqueGridOptimizer final : public Optimizer {
 public:
  static ParameterSchema schema() {
    ParameterSchema s;
    s.integer("count", 0).range(0, 1000000).describe("views to place; 0 = the initial network's count");
    s.real("altitude_m", 25.0).min(0.1).with_unit("m").describe("altitude above the proxy's ground");
    return s;
  }

  explicit ObliqueGridOptimizer(const ParameterSet& params)
      : count_(static_cast<std::size_t>(params.get_int("count"))), altitude_m_(params.get_real("altitude_m")) {}

  void setup(const OptimizationProblem& problem) override {
    check_placement_problem(problem, "oblique_grid");
    problem_ = problem;
  }

  OptimizationResult solve(const Termination&) override {
    const std::size_t count = count_ > 0 ? count_ : problem_.initial_views.size();
    if (count == 0) {
      throw ConfigError("optimizer 'oblique_grid': count = 0 takes the initial network's count, but the initial "
                        "network is empty; set optimizer.count");
    }
    const auto start = std::chrono::steady_clock::now();
    const InitialNetwork network = oblique_grid(placement_area(problem_), count, altitude_m_, problem_.airspace);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    OptimizationResult result = placement_result(problem_, network, "oblique_grid", elapsed);
    result.details["requested"] = count;
    return result;
  }

 private:
  std::size_t count_;
  double altitude_m_;
  OptimizationProblem problem_;
};

}  // namespace
}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::Optimizer, reconplan::ObliqueGridOptimizer, "oblique_grid",
                        "baseline: oblique grid of Fig. 11 (20 % nadir, 4 × 20 % at 45°), no optimization")
