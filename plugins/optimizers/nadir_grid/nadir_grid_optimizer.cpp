// Optimizer plugin `nadir_grid` (baseline, paper §5 and Fig. 11): places the nadir grid of the
// common flight-planning apps over the proxy's footprint — flight lines along north at a fixed
// altitude above the ground, spaced by the image footprint and the overlaps — and optimizes
// nothing. Views that the airspace forbids are moved into it (or dropped, with a warning).
#include <chrono>

#include "reconplan/config/option_schema.h"
#include "reconplan/planning/baseline_placement.h"
#include "reconplan/planning/initial_views_config.h"
#include "reconplan/plugin/plugin.h"

namespace reconplan {
namespace {

class NadirGridOptimizer final : public Optimizer {
 public:
  // The keys of the initial_views section's nadir grid, declared once in planning.
  static ParameterSchema schema() { return nadir_grid_option_schema().schema(); }

  explicit NadirGridOptimizer(const ParameterSet& params) : options_(nadir_grid_option_schema().read(params)) {}

  void setup(const OptimizationProblem& problem) override {
    check_placement_problem(problem, "nadir_grid");
    problem_ = problem;
  }

  OptimizationResult solve(const Termination&) override {
    const auto start = std::chrono::steady_clock::now();
    const InitialNetwork network = nadir_grid(placement_area(problem_), problem_.camera, options_, problem_.airspace);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    OptimizationResult result = placement_result(problem_, network, "nadir_grid", elapsed);
    result.details["altitude_m"] = network_altitude(options_, problem_.camera);
    return result;
  }

 private:
  NadirGridOptions options_;
  OptimizationProblem problem_;
};

}  // namespace
}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::Optimizer, reconplan::NadirGridOptimizer, "nadir_grid",
                        "baseline: nadir grid flight lines by altitude and overlaps, no optimization")
