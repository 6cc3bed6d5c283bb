// Tour plugin `ompl`: the visit order optimised on collision-free leg lengths. A leg whose
// straight line is safe costs its length; a blocked leg costs the length of its path through
// the airspace, planned by OMPL (one shared roadmap for a PRM-type planner). Costs are computed
// lazily and cached, only for the pairs the local search (the shared 2-opt + Or-opt of
// core/reconplan/tour/two_opt.h, started from straight-line nearest-neighbour tours) looks at.
// The legs of the final tour, planned paths included, are returned in TourResult::legs.
#include <chrono>
#include <unordered_map>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "leg_planner.h"
#include "reconplan/plugin/plugin.h"
#include "reconplan/tour/local_search_options.h"
#include "reconplan/tour/tour_legs.h"
#include "reconplan/tour/tour_solver.h"
#include "reconplan/tour/two_opt.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

// Cost of a leg without a path: large enough that the search removes it whenever it can, finite
// so that sums stay ordered.
constexpr double kUnreachableCost = 1e7;

class OmplTour final : public TourSolver {
 public:
  struct Options : TourSearchOptions {
    std::string planner = "LazyPRMstar";
    double query_time_s = 2.0;
    Options() { search.restarts = 4; }  // each restart plans legs: fewer than two_opt's 8
  };
  static const OptionSchema<Options>& options_schema() {
    static const OptionSchema<Options> schema = [] {
      OptionSchema<Options> s;
      // PRM, PRMstar, LazyPRM, LazyPRMstar share one roadmap for all legs; RRT, RRTConnect,
      // RRTstar, InformedRRTstar, BITstar run once per blocked leg.
      s.field("planner", &Options::planner).one_of(LegPlanner::planner_names()).describe("OMPL planner for blocked legs");
      s.field("query_time_s", &Options::query_time_s).range(0.001, 600).with_unit("s")
          .describe("time limit of one blocked-leg query");
      add_local_search_fields(s, "seed of restarts and OMPL sampling; 0 = the problem's seed");
      return s;
    }();
    return schema;
  }
  static ParameterSchema schema() { return options_schema().schema(); }

  explicit OmplTour(const ParameterSet& params) : OmplTour(options_schema().read(params)) {}
  explicit OmplTour(const Options& o)
      : planner_name_(o.planner), query_time_s_(o.query_time_s), seed_(o.seed), options_(o.search) {}

  void setup(const TourProblem& problem) override {
    validate_tour_problem(problem);
    problem_ = problem;
    nodes_ = tour_nodes(problem_);
    legs_.clear();
    planner_.reset();
    if (problem_.airspace != nullptr) {
      planner_ = std::make_unique<LegPlanner>(*problem_.airspace, planner_name_, query_time_s_,
                                              seed_ != 0 ? seed_ : problem_.seed);
    } else {
      spdlog::warn("tour 'ompl': no airspace given, all legs are straight lines");
    }
  }

  TourResult solve(const Termination& termination) override {
    if (nodes_.empty()) throw Error("tour 'ompl': solve() called before setup() (a programming error)");
    const auto start = std::chrono::steady_clock::now();
    tsp::LocalSearchOptions options = options_;
    options.seed = seed_ != 0 ? seed_ : problem_.seed;
    const tsp::CostFunction cost = [this](std::uint32_t i, std::uint32_t j) { return leg(i, j).cost; };
    const auto search = tsp::improve_tour(nodes_, cost, options, termination);

    std::vector<std::uint32_t> order;
    std::vector<std::vector<Vec3d>> legs;
    for (std::size_t i = 1; i < search.tour.size(); ++i) order.push_back(search.tour[i] - 1);
    for (std::size_t i = 0; i < search.tour.size(); ++i) {
      const std::uint32_t from = search.tour[i], to = search.tour[(i + 1) % search.tour.size()];
      const Leg& l = leg(from, to);
      if (!l.reachable) {
        throw InputError(fmt::format(
            "tour 'ompl': no collision-free path between {} and {} was found within {} s; the view is unreachable "
            "(raise query_time_s, or remove the view)",
            from == 0 ? std::string("home") : fmt::format("view {}", from - 1),
            to == 0 ? std::string("home") : fmt::format("view {}", to - 1), query_time_s_));
      }
      std::vector<Vec3d> polyline = l.path.empty() ? std::vector<Vec3d>{nodes_[from], nodes_[to]} : l.path;
      if ((polyline.front() - nodes_[from]).norm() > 1e-9) std::reverse(polyline.begin(), polyline.end());
      legs.push_back(std::move(polyline));
    }
    TourResult result = make_tour_result(problem_, std::move(order), std::move(legs));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::size_t blocked = 0;
    for (const auto& [key, l] : legs_) blocked += l.path.empty() && l.reachable ? 0 : 1;
    result.details["solver"] = "ompl";
    result.details["planner"] = planner_name_;
    result.details["restarts_run"] = search.restarts_run;
    result.details["restart_lengths_m"] = search.restart_costs;
    result.details["legs_evaluated"] = legs_.size();
    result.details["blocked_legs_planned"] = blocked;
    result.details["planner_queries"] = planner_ ? planner_->queries() : 0;
    result.details["planner_failures"] = planner_ ? planner_->failures() : 0;
    result.details["roadmap_vertices"] = planner_ ? planner_->roadmap_vertices() : 0;
    result.details["terminated_early"] = search.terminated;
    result.details["solve_time_s"] = seconds;
    spdlog::info("tour 'ompl': {} views, tour {:.1f} m, {} rerouted legs, {} blocked of {} legs evaluated, {:.2f} s",
                 problem_.stops.size(), result.length_m, result.rerouted_legs, blocked, legs_.size(), seconds);
    return result;
  }

  void clear() override {
    legs_.clear();
    planner_.reset();
    nodes_.clear();
  }

 private:
  struct Leg {
    double cost = 0.0;
    bool reachable = true;
    std::vector<Vec3d> path;  ///< empty: the straight line (from the lower to the higher node)
  };

  const Leg& leg(std::uint32_t i, std::uint32_t j) {
    if (i > j) std::swap(i, j);
    const std::uint64_t key = static_cast<std::uint64_t>(i) * nodes_.size() + j;
    auto it = legs_.find(key);
    if (it != legs_.end()) return it->second;
    Leg l;
    const Vec3d &a = nodes_[i], &b = nodes_[j];
    l.cost = (a - b).norm();
    if (i != j && problem_.airspace != nullptr && !problem_.airspace->is_segment_safe(a, b)) {
      auto path = planner_->plan(a, b);
      if (path) {
        l.cost = polyline_length(*path);
        l.path = std::move(*path);
      } else {
        l.reachable = false;
        l.cost = kUnreachableCost + l.cost;
      }
    }
    return legs_.emplace(key, std::move(l)).first->second;
  }

  std::string planner_name_;
  double query_time_s_;
  std::uint64_t seed_;
  tsp::LocalSearchOptions options_;
  TourProblem problem_;
  std::vector<Vec3d> nodes_;
  std::unique_ptr<LegPlanner> planner_;
  std::unordered_map<std::uint64_t, Leg> legs_;
};

}  // namespace
}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::TourSolver, reconplan::OmplTour, "ompl",
                        "2-opt + Or-opt on collision-free leg lengths; blocked legs planned by OMPL on one roadmap")
