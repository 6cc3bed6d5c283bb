// Tour plugin `two_opt`: random-restart 2-opt followed by Or-opt (§4.4) on straight-line leg
// costs, starting and ending at home. With an airspace every straight leg is checked with
// Airspace::is_segment_safe; unsafe legs are reported in TourResult::details ("unsafe_legs") and
// left to the trajectory stage, which reroutes them.
#include <chrono>

#include <spdlog/spdlog.h>

#include "reconplan/plugin/plugin.h"
#include "reconplan/tour/local_search_options.h"
#include "reconplan/tour/tour_legs.h"
#include "reconplan/tour/tour_solver.h"
#include "reconplan/tour/two_opt.h"

namespace reconplan {
namespace {

class TwoOptTour final : public TourSolver {
 public:
  using Options = TourSearchOptions;
  static const OptionSchema<Options>& options_schema() {
    static const OptionSchema<Options> schema = [] {
      OptionSchema<Options> s;
      add_local_search_fields(s, "seed of the restarts; 0 = the problem's seed");
      s.field("start", [](Options& o) -> tsp::StartTour& { return o.search.start; },
              std::vector<std::pair<std::string, tsp::StartTour>>{{"nearest_neighbour", tsp::StartTour::NearestNeighbour},
                                                                  {"random", tsp::StartTour::Random}})
          .describe("start tours of restarts >= 1: nearest_neighbour (from a random view) or random (a permutation)");
      return s;
    }();
    return schema;
  }
  static ParameterSchema schema() { return options_schema().schema(); }

  explicit TwoOptTour(const ParameterSet& params) {
    const Options o = options_schema().read(params);
    options_ = o.search;
    seed_ = o.seed;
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
