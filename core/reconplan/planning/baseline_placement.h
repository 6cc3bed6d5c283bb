#pragma once
// Shared by the baseline "optimizers" (plugins nadir_grid, oblique_grid, greedy_nbv): they place
// views instead of moving them, and report the result the way every optimizer does (views set on
// the backend, one history record with the final figures) so that a comparison of methods is a
// change of config (`--set optimizer=nadir_grid`).
#include <cstdint>
#include <vector>

#include "reconplan/optimize/optimizer.h"
#include "reconplan/planning/initial_views.h"

namespace reconplan {

/// Throws Error if the problem has no backend (a programming error of the caller).
void check_placement_problem(const OptimizationProblem& problem, const char* optimizer);

/// The footprint to cover: the proxy's bounds, its lowest point as the ground.
NetworkArea placement_area(const OptimizationProblem& problem);

/// Sets the views on the backend and fills the result: views, the one history record, details
/// (placed, dropped, moved into the airspace). Throws InputError if no view could be placed.
OptimizationResult placement_result(const OptimizationProblem& problem, const InitialNetwork& network,
                                    const char* optimizer, double elapsed_s);

}  // namespace reconplan
