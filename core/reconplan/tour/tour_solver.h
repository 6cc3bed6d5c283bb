#pragma once
// The tour plugin kind: the visit order of the views and the collision-free legs between them,
// starting and ending at the home (take-off) position.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/airspace/airspace.h"
#include "reconplan/geometry/types.h"
#include "reconplan/util/termination.h"

namespace reconplan {

struct TourProblem {
  std::vector<Vec3d> stops;                 ///< view positions
  Vec3d home = Vec3d::Zero();               ///< take-off and landing position (in the airspace)
  const Airspace* airspace = nullptr;       ///< may be null: straight legs, no safety checks
  std::uint64_t seed = 1;
};

struct TourResult {
  std::vector<std::uint32_t> order;         ///< permutation of stop indices
  /// legs[0]: home → stops[order[0]], legs[i]: stops[order[i-1]] → stops[order[i]],
  /// legs[n]: stops[order[n-1]] → home. Each is a polyline including both end points; a safe
  /// straight leg has two points.
  std::vector<std::vector<Vec3d>> legs;
  double length_m = 0.0;                    ///< sum of leg polyline lengths
  std::size_t rerouted_legs = 0;            ///< legs that are not straight
  nlohmann::json details = nlohmann::json::object();
};

class TourSolver {
 public:
  virtual ~TourSolver() = default;
  virtual void setup(const TourProblem& problem) = 0;
  virtual TourResult solve(const Termination& termination) = 0;
  virtual void clear() {}
};

}  // namespace reconplan
