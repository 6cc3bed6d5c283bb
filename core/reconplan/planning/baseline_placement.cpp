#include "reconplan/planning/baseline_placement.h"

#include <string>

#include "reconplan/util/error.h"

namespace reconplan {

void check_placement_problem(const OptimizationProblem& problem, const char* optimizer) {
  if (!problem.backend) throw Error(std::string("optimizer '") + optimizer + "': setup() without a backend");
}

NetworkArea placement_area(const OptimizationProblem& problem) {
  if (problem.scene_bounds.isEmpty()) {
    throw InputError("the scene bounds of the optimization problem are empty (no proxy geometry?)");
  }
  return NetworkArea{.bounds = problem.scene_bounds, .inside = {}};
}

OptimizationResult placement_result(const OptimizationProblem& problem, const InitialNetwork& network,
                                    const char* optimizer, double elapsed_s) {
  if (network.views.empty()) {
    throw InputError(std::string("optimizer '") + optimizer +
                     "': no view could be placed inside the safe airspace (check its altitude_m against "
                     "airspace.ceiling_above_ground_m and the scene)");
  }
  OptimizationResult result;
  result.views = network.views;
  problem.backend->set_views(result.views);
  const EngineFigures figures = problem.backend->figures();
  IterationRecord record;
  record.elapsed_s = elapsed_s;
  record.objective = figures.objective;
  record.num_unseen = figures.num_unseen;
  record.fraction_h_ge_hmax = figures.fraction_h_ge_hmax;
  result.history.push_back(record);
  result.termination_reason = "placed";
  result.details = {{"placed", network.views.size()}, {"dropped", network.dropped},
                    {"moved_into_airspace", network.moved}};
  return result;
}

}  // namespace reconplan
