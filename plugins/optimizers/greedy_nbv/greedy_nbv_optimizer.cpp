// Optimizer plugin `greedy_nbv` (baseline): greedy next-best-view selection. Starting from no
// views, it adds, one at a time, the candidate view with the largest marginal objective gain
// (most negative ΔO) until the view budget is spent. Candidates are the safe cells of a regular 3D
// grid over the airspace (candidate_grid.h), each with the best orientation of the engine's
// spherical-histogram search (Backend::evaluate_candidates, batched).
//
// Evaluating every candidate after every pick costs count × candidates evaluations, so the gains
// are kept and refreshed lazily: after a pick only the `lazy_batch` candidates with the best
// remembered gain are re-evaluated (a pick only changes the gains of candidates that see what it
// sees), and every `refresh_interval` picks all of them are. With the pair-based heuristic a gain
// can also grow when a partner view arrives; the periodic full refresh catches those.
#include <algorithm>
#include <chrono>
#include <numeric>

#include <spdlog/spdlog.h>

#include "candidate_grid.h"
#include "reconplan/config/option_schema.h"
#include "reconplan/planning/baseline_placement.h"
#include "reconplan/plugin/plugin.h"
#include "reconplan/util/error.h"
#include "reconplan/util/progress.h"

namespace reconplan {
namespace {

class GreedyNbvOptimizer final : public Optimizer {
 public:
  struct Options {
    std::size_t count = 0;
    CandidateGridOptions grid;
    std::size_t lazy_batch = 48;
    std::size_t refresh_interval = 10;
    double max_time_s = 0.0;
  };
  static const OptionSchema<Options>& options_schema() {
    static const OptionSchema<Options> schema = [] {
      using O = Options;
      OptionSchema<O> s;
      s.field("count", &O::count).range(0, 1000000).describe("views to place; 0 = the initial network's count");
      s.field("max_candidates", [](O& o) -> std::size_t& { return o.grid.max_candidates; }).range(1, 10000000)
          .describe("about this many candidate positions");
      s.field("max_height_above_scene_m", [](O& o) -> double& { return o.grid.max_height_above_scene_m; }).min(0.1)
          .with_unit("m").describe("top of the candidate grid above the scene's highest point");
      s.field("lazy_batch", &O::lazy_batch).range(0, 10000000).describe("candidates re-evaluated after each pick; 0 = all");
      s.field("refresh_interval", &O::refresh_interval).range(0, 10000000)
          .describe("picks between full re-evaluations of all candidates; 0 = only the first");
      s.field("max_time_s", &O::max_time_s).min(0.0).with_unit("s").describe("wall time limit; 0 = none");
      return s;
    }();
    return schema;
  }
  static ParameterSchema schema() { return options_schema().schema(); }

  explicit GreedyNbvOptimizer(const ParameterSet& params) : GreedyNbvOptimizer(options_schema().read(params)) {}
  explicit GreedyNbvOptimizer(const Options& o)
      : count_(o.count),
        lazy_batch_(o.lazy_batch),
        refresh_interval_(o.refresh_interval),
        max_time_s_(o.max_time_s),
        grid_(o.grid) {}

  void setup(const OptimizationProblem& problem) override {
    check_placement_problem(problem, "greedy_nbv");
    problem_ = problem;
  }

  OptimizationResult solve(const Termination& termination) override {
    const std::size_t budget = count_ > 0 ? count_ : problem_.initial_views.size();
    if (budget == 0) {
      throw ConfigError("optimizer 'greedy_nbv': count = 0 takes the initial network's count, but the initial "
                        "network is empty; set optimizer.count");
    }
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    double spacing = 0.0;
    const std::vector<Vec3d> positions = candidate_grid(problem_.scene_bounds, problem_.airspace, grid_, &spacing);
    if (positions.empty()) throw InputError("greedy_nbv: no candidate position lies in the safe airspace");
    spdlog::info("greedy_nbv: {} candidate positions (grid spacing {:.2f} m), budget {} views", positions.size(),
                 spacing, budget);

    Backend& backend = *problem_.backend;
    backend.set_views({});
    std::vector<CandidateQuery> all(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) all[i].position = positions[i];
    std::vector<CandidateResult> known(positions.size());

    OptimizationResult result;
    const auto evaluate = [&](const std::vector<std::size_t>& ids) {
      std::vector<CandidateQuery> queries(ids.size());
      std::vector<CandidateResult> answers(ids.size());
      for (std::size_t k = 0; k < ids.size(); ++k) queries[k] = all[ids[k]];
      backend.evaluate_candidates(queries, answers);
      for (std::size_t k = 0; k < ids.size(); ++k) known[ids[k]] = answers[k];
      result.candidate_evaluations += ids.size();
    };
    std::vector<std::size_t> everyone(positions.size());
    std::iota(everyone.begin(), everyone.end(), std::size_t{0});

    Progress progress("greedy_nbv", budget);
    result.termination_reason = "view_budget";
    for (std::size_t pick = 0; pick < budget; ++pick) {
      if (termination.should_stop() || (max_time_s_ > 0.0 && elapsed() > max_time_s_)) {
        result.termination_reason = "time_limit";
        break;
      }
      const bool full = pick == 0 || lazy_batch_ == 0 || lazy_batch_ >= positions.size() ||
                        (refresh_interval_ > 0 && pick % refresh_interval_ == 0);
      std::vector<std::size_t> ids = everyone;
      if (!full) {
        // The best remembered gains; ties by index keep the choice independent of the sort.
        std::partial_sort(ids.begin(), ids.begin() + static_cast<long>(lazy_batch_), ids.end(),
                          [&](std::size_t a, std::size_t b) {
                            return known[a].delta_objective != known[b].delta_objective
                                       ? known[a].delta_objective < known[b].delta_objective
                                       : a < b;
                          });
        ids.resize(lazy_batch_);
        std::sort(ids.begin(), ids.end());
      }
      evaluate(ids);
      std::size_t best = ids.front();
      for (std::size_t id : ids) {
        if (known[id].delta_objective < known[best].delta_objective) best = id;
      }
      if (!(known[best].delta_objective < 0.0)) {
        result.termination_reason = "no_gain";
        spdlog::info("greedy_nbv: no candidate improves the objective after {} views", pick);
        break;
      }
      backend.add_view(known[best].pose);
      result.views.push_back(known[best].pose);
      ++result.iterations;
      const EngineFigures figures = backend.figures();
      result.history.push_back(
          {result.iterations, elapsed(), figures.objective, figures.num_unseen, figures.fraction_h_ge_hmax});
      progress.update(pick + 1, "O=" + std::to_string(static_cast<long long>(figures.objective)));
    }
    const bool complete = result.termination_reason == "view_budget";
    progress.finish(complete ? std::string() : "stopped: " + result.termination_reason, complete);
    if (result.views.empty()) throw InputError("greedy_nbv: no candidate view sees any sample");
    if (!complete) {
      spdlog::warn("greedy_nbv: stopped ({}) after {} of {} views: the plan has fewer views than its budget{}",
                   result.termination_reason, result.views.size(), budget,
                   result.termination_reason == "time_limit" ? " (raise optimizer.max_time_s or lower max_candidates)" : "");
    }
    result.details = {{"candidates", positions.size()}, {"grid_spacing_m", spacing}, {"budget", budget}};
    return result;
  }

 private:
  std::size_t count_, lazy_batch_, refresh_interval_;
  double max_time_s_;
  CandidateGridOptions grid_;
  OptimizationProblem problem_;
};

}  // namespace
}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::Optimizer, reconplan::GreedyNbvOptimizer, "greedy_nbv",
                        "baseline: greedy next best view from a candidate grid by marginal objective gain")
