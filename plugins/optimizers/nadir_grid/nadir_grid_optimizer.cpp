// Optimizer plugin `nadir_grid` (baseline, paper §5 and Fig. 11): places the nadir grid of the
// common flight-planning apps over the proxy's footprint — flight lines along north at a fixed
// altitude above the ground, spaced by the image footprint and the overlaps — and optimizes
// nothing. Views that the airspace forbids are moved into it (or dropped, with a warning).
//
// | parameter       | type | default | meaning                                                    |
// |-----------------|------|---------|------------------------------------------------------------|
// | altitude_m      | real | 25      | above the proxy's ground; ignored if target_gsd_m > 0      |
// | target_gsd_m    | real | 0       | > 0: the altitude whose nadir GSD this is                  |
// | forward_overlap | real | 0.8     | overlap along the flight lines (image height)              |
// | side_overlap    | real | 0.8     | overlap between flight lines (image width)                 |
#include <chrono>

#include "reconplan/planning/baseline_placement.h"
#include "reconplan/plugin/plugin.h"

namespace reconplan {
namespace {

class NadirGridOptimizer final : public Optimizer {
 public:
  static ParameterSchema schema() {
    ParameterSchema s;
    s.real("altitude_m", 25.0).min(0.1).with_unit("m").describe("altitude above the proxy's ground");
    s.real("target_gsd_m", 0.0).min(0.0).with_unit("m")
        .describe("> 0: fly at the altitude with this nadir ground sample distance (overrides altitude_m)");
    s.real("forward_overlap", 0.8).range(0.0, 0.99).describe("image overlap along the flight lines");
    s.real("side_overlap", 0.8).range(0.0, 0.99).describe("image overlap between flight lines");
    return s;
  }

  explicit NadirGridOptimizer(const ParameterSet& params) {
    options_.altitude_m = params.get_real("altitude_m");
    options_.target_gsd_m = params.get_real("target_gsd_m");
    options_.forward_overlap = params.get_real("forward_overlap");
    options_.side_overlap = params.get_real("side_overlap");
  }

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
