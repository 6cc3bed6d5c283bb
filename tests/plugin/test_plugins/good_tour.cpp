// A minimal, correct tour plugin for the loader tests: visits the stops in index order (or in
// reverse), straight legs. Parameters:
//   reverse    bool  false  visit the stops in reverse index order
//   min_stops  int   0      [0, 1000]  setup() rejects problems with fewer stops
//   max_stops  int   1000   [0, 1000]  must be >= min_stops (checked by the constructor)
#include <numeric>

#include "reconplan/plugin/plugin.h"
#include "reconplan/tour/tour_solver.h"
#include "reconplan/util/error.h"

namespace {

class IndexOrderTour : public reconplan::TourSolver {
 public:
  static reconplan::ParameterSchema schema() {
    reconplan::ParameterSchema s;
    s.boolean("reverse", false).describe("visit the stops in reverse index order");
    s.integer("min_stops", 0).range(0, 1000).describe("setup() rejects problems with fewer stops");
    s.integer("max_stops", 1000).range(0, 1000).describe("must be >= min_stops");
    return s;
  }

  explicit IndexOrderTour(const reconplan::ParameterSet& params)
      : reverse_(params.get_bool("reverse")), min_stops_(params.get_int("min_stops")) {
    if (params.get_int("max_stops") < min_stops_) params.fail("max_stops", "max_stops must be >= min_stops");
  }

  void setup(const reconplan::TourProblem& problem) override {
    if (static_cast<std::int64_t>(problem.stops.size()) < min_stops_) throw reconplan::Error("too few stops");
    problem_ = problem;
  }

  reconplan::TourResult solve(const reconplan::Termination&) override {
    reconplan::TourResult result;
    result.order.resize(problem_.stops.size());
    std::iota(result.order.begin(), result.order.end(), 0u);
    if (reverse_) std::reverse(result.order.begin(), result.order.end());
    reconplan::Vec3d at = problem_.home;
    for (std::uint32_t i : result.order) {
      result.legs.push_back({at, problem_.stops[i]});
      result.length_m += (problem_.stops[i] - at).norm();
      at = problem_.stops[i];
    }
    result.legs.push_back({at, problem_.home});
    result.length_m += (problem_.home - at).norm();
    return result;
  }

 private:
  bool reverse_;
  std::int64_t min_stops_;
  reconplan::TourProblem problem_;
};

}  // namespace

RECONPLAN_EXPORT_PLUGIN(reconplan::TourSolver, IndexOrderTour, "good", "visits the stops in index order (test plugin)")
