// Tour plugin `two_opt`: random-restart 2-opt followed by Or-opt (§4.4) on straight-line leg
// costs, starting and ending at home. With an airspace every straight leg is checked with
// Airspace::is_segment_safe; unsafe legs are reported in TourResult::details ("unsafe_legs") and
// left to the trajectory stage, which reroutes them.
//
// | parameter          | type   | default           | meaning                                              |
// |--------------------|--------|-------------------|------------------------------------------------------|
// | restarts           | int    | 8                 | independent starts of the local search (best kept)   |
// | seed               | int    | 0                 | seed of the restarts; 0 = the problem's seed         |
// | neighbours         | int    | 10                | neighbour list size (k nearest views)                |
// | or_opt             | bool   | true              | Or-opt moves after 2-opt                             |
// | max_segment_length | int    | 3                 | longest segment moved by Or-opt                      |
// | start              | string | nearest_neighbour | start tours of restarts ≥ 1: nearest_neighbour (from |
// |                    |        |                   | a random view) or random (random permutation)        |
#include <chrono>

#include <spdlog/spdlog.h>

#include "reconplan/plugin/plugin.h"
#include "reconplan/tour/tour_legs.h"
#include "reconplan/tour/tour_solver.h"
#include "reconplan/tour/two_opt.h"

namespace reconplan {
namespace {

class TwoOptTour final : public TourSolver {
 public:
  static ParameterSchema schema() {
    ParameterSchema s;
    s.integer("restarts", 8).range(1, 100000).describe("independent starts of the local search (best kept)");
    s.integer("seed", 0).min(0).describe("seed of the restarts; 0 = the problem's seed");
    s.integer("neighbours", 10).range(1, 1000).describe("neighbour list size (k nearest views)");
    s.boolean("or_opt", true).describe("Or-opt moves after 2-opt");
    s.integer("max_segment_length", 3).range(1, 10).describe("longest segment moved by Or-opt");
    s.text("start", "nearest_neighbour")
        .one_of({"nearest_neighbour", "random"})
        .describe("start tours of restarts >= 1");
    return s;
  }

  explicit TwoOptTour(const ParameterSet& params) {
    options_.restarts = static_cast<int>(params.get_int("restarts"));
    seed_ = static_cast<std::uint64_t>(params.get_int("seed"));
    options_.neighbours = static_cast<int>(params.get_int("neighbours"));
    options_.or_opt = params.get_bool("or_opt");
    options_.max_segment_length = static_cast<int>(params.get_int("max_segment_length"));
    options_.start = params.get_string("start") == "random" ? tsp::StartTour::Random : tsp::StartTour::NearestNeighbour;
  }

  void setup(const TourProblem& problem) override {
    validate_tour_problem(problem);
    problem_ = problem;
    nodes_ = tour_nodes(problem_);
  }

  TourResult solve(const Termination& termination) override {
    const auto start = std::chrono::steady_clock::now();
    tsp::LocalSearchOptions options = options_;
    options.seed = seed_ != 0 ? seed_ : problem_.seed;
    const auto search = tsp::improve_tour(nodes_, tsp::euclidean_cost(nodes_), options, termination);

    std::vector<std::uint32_t> order;
    order.reserve(search.tour.size() - 1);
    for (std::size_t i = 1; i < search.tour.size(); ++i) order.push_back(search.tour[i] - 1);
    auto legs = straight_legs(problem_, order);
    TourResult result = make_tour_result(problem_, std::move(order), std::move(legs));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.details["solver"] = "two_opt";
    result.details["restarts_run"] = search.restarts_run;
    result.details["restart_lengths_m"] = search.restart_costs;
    result.details["two_opt_moves"] = search.two_opt_moves;
    result.details["or_opt_moves"] = search.or_opt_moves;
    result.details["terminated_early"] = search.terminated;
    result.details["solve_time_s"] = seconds;
    if (problem_.airspace != nullptr && result.details["num_unsafe_legs"].get<std::size_t>() > 0) {
      spdlog::info("two_opt: {} of {} straight legs leave the airspace; the trajectory stage reroutes them",
                   result.details["num_unsafe_legs"].get<std::size_t>(), result.legs.size());
    }
    spdlog::info("two_opt: {} views, tour {:.1f} m in {:.3f} s ({} restarts)", problem_.stops.size(),
                 result.length_m, seconds, search.restarts_run);
    return result;
  }

  void clear() override {
    problem_ = {};
    nodes_.clear();
  }

 private:
  tsp::LocalSearchOptions options_;
  std::uint64_t seed_ = 0;
  TourProblem problem_;
  std::vector<Vec3d> nodes_;
};

}  // namespace
}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::TourSolver, reconplan::TwoOptTour, "two_opt",
                        "random-restart 2-opt + Or-opt on straight legs (§4.4); reports unsafe legs")
