#include "reconplan/tour/tour_legs.h"

#include <cmath>

#include <fmt/format.h>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

std::string format_point(const Vec3d& p) { return fmt::format("({:.2f}, {:.2f}, {:.2f})", p.x(), p.y(), p.z()); }

}  // namespace

void validate_tour_problem(const TourProblem& problem) {
  if (problem.stops.empty()) {
    throw InputError("tour: no views to visit (the view planning stage produced none; check initial_views)");
  }
  if (!problem.home.allFinite()) throw InputError("tour: the home position is not finite");
  for (std::size_t i = 0; i < problem.stops.size(); ++i) {
    if (!problem.stops[i].allFinite()) throw InputError(fmt::format("tour: view {} has a non-finite position", i));
  }
  if (problem.airspace == nullptr) return;
  if (!problem.airspace->is_safe(problem.home)) {
    throw InputError(fmt::format(
        "tour: the home position {} is outside the safe airspace (inside a building, below the floor or out "
        "of bounds); set flights.home to a free point on the ground or use 'auto'",
        format_point(problem.home)));
  }
  for (std::size_t i = 0; i < problem.stops.size(); ++i) {
    if (!problem.airspace->is_safe(problem.stops[i])) {
      throw InputError(fmt::format("tour: view {} at {} is outside the safe airspace; every view must be flyable",
                                   i, format_point(problem.stops[i])));
    }
  }
}

std::vector<Vec3d> tour_nodes(const TourProblem& problem) {
  std::vector<Vec3d> nodes;
  nodes.reserve(problem.stops.size() + 1);
  nodes.push_back(problem.home);
  nodes.insert(nodes.end(), problem.stops.begin(), problem.stops.end());
  return nodes;
}

std::vector<std::vector<Vec3d>> straight_legs(const TourProblem& problem, const std::vector<std::uint32_t>& order) {
  std::vector<std::vector<Vec3d>> legs;
  legs.reserve(order.size() + 1);
  Vec3d previous = problem.home;
  for (std::uint32_t stop : order) {
    legs.push_back({previous, problem.stops[stop]});
    previous = problem.stops[stop];
  }
  legs.push_back({previous, problem.home});
  return legs;
}

double polyline_length(const std::vector<Vec3d>& polyline) {
  double length = 0.0;
  for (std::size_t i = 1; i < polyline.size(); ++i) length += (polyline[i] - polyline[i - 1]).norm();
  return length;
}

std::vector<std::size_t> unsafe_legs(const Airspace* airspace, const std::vector<std::vector<Vec3d>>& legs) {
  std::vector<std::size_t> unsafe;
  if (airspace == nullptr) return unsafe;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    for (std::size_t k = 1; k < legs[i].size(); ++k) {
      if (!airspace->is_segment_safe(legs[i][k - 1], legs[i][k])) {
        unsafe.push_back(i);
        break;
      }
    }
  }
  return unsafe;
}

TourResult make_tour_result(const TourProblem& problem, std::vector<std::uint32_t> order,
                            std::vector<std::vector<Vec3d>> legs) {
  TourResult result;
  result.order = std::move(order);
  result.legs = std::move(legs);
  for (const auto& leg : result.legs) {
    result.length_m += polyline_length(leg);
    if (leg.size() > 2) ++result.rerouted_legs;
  }
  if (problem.airspace != nullptr) {
    const auto unsafe = unsafe_legs(problem.airspace, result.legs);
    result.details["unsafe_legs"] = unsafe;
    result.details["num_unsafe_legs"] = unsafe.size();
  }
  return result;
}

}  // namespace reconplan
