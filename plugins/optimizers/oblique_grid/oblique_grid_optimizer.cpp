// Optimizer plugin `oblique_grid` (baseline, paper Fig. 11): N views, 20 % nadir and 20 % pitched
// 45° towards each of north, east, south and west, each group a regular grid over the proxy's
// footprint at a fixed altitude; nothing is optimized. N defaults to the initial network's count so
// that methods are compared at equal view count.
#include <chrono>

#include "reconplan/config/option_schema.h"
#include "reconplan/planning/baseline_placement.h"
#include "reconplan/plugin/plugin.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

class ObliqueGridOptimizer final : public Optimizer {
 public:
  struct Options {
    std::size_t count = 0;
    double altitude_m = 25.0;
  };
  static const OptionSchema<Options>& options_schema() {
    static const OptionSchema<Options> schema = [] {
      OptionSchema<Options> s;
      s.field("count", &Options::count).range(0, 1000000).describe("views to place; 0 = the initial network's count");
      s.field("altitude_m", &Options::altitude_m).min(0.1).with_unit("m").describe("altitude above the proxy's ground");
      return s;
    }();
    return schema;
  }
  static ParameterSchema schema() { return options_schema().schema(); }

  explicit ObliqueGridOptimizer(const ParameterSet& params) : ObliqueGridOptimizer(options_schema().read(params)) {}
  explicit ObliqueGridOptimizer(const Options& o) : count_(o.count), altitude_m_(o.altitude_m) {}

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
