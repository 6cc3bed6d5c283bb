#pragma once
// Helpers shared by the tour plugins: checking a TourProblem, turning a visit order and its leg
// polylines into a TourResult, and testing legs against the airspace.
#include <cstdint>
#include <vector>

#include "reconplan/tour/tour_solver.h"

namespace reconplan {

/// Throws InputError if the problem is unusable: no stops, a non-finite coordinate, or (with an
/// airspace) a home position or a stop outside the safe airspace. The message names the position
/// and says how to fix it.
void validate_tour_problem(const TourProblem& problem);

/// The node positions of a problem as the tour local search sees them: [home, stops...].
std::vector<Vec3d> tour_nodes(const TourProblem& problem);

/// Straight legs for `order`: home → stops[order[0]] → ... → home.
std::vector<std::vector<Vec3d>> straight_legs(const TourProblem& problem, const std::vector<std::uint32_t>& order);

double polyline_length(const std::vector<Vec3d>& polyline);

/// Indices of the legs with a segment that leaves the airspace (none without an airspace).
std::vector<std::size_t> unsafe_legs(const Airspace* airspace, const std::vector<std::vector<Vec3d>>& legs);

/// Fills order, legs, length_m, rerouted_legs (legs with more than two points) and, with an
/// airspace, details["unsafe_legs"] (indices) and details["num_unsafe_legs"].
TourResult make_tour_result(const TourProblem& problem, std::vector<std::uint32_t> order,
                            std::vector<std::vector<Vec3d>> legs);

}  // namespace reconplan
