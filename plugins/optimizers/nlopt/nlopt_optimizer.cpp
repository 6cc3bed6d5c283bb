// Optimizer plugin `nlopt`: the scheduling of `simplex` (the shared ViewScheduler), with each
// view's position optimized per round by an NLopt derivative-free local algorithm inside a box
// around the view (clipped to the airspace bounds), the airspace as a penalty, and the
// orientation of every candidate from the backend's histogram search. NLopt is callback-driven:
// every view's round runs on a worker thread whose objective callback hands its point to the
// scheduler, so one backend call evaluates one point of every view in the set (see
// core/reconplan/optimize/callback_search.h).
//
// | parameter              | type | default  | meaning                                                |
// |------------------------|------|----------|--------------------------------------------------------|
// | algorithm              | text | LN_SBPLX | LN_SBPLX, LN_NELDERMEAD, LN_BOBYQA, LN_COBYLA,         |
// |                        |      |          | LN_NEWUOA_BOUND                                        |
// | evaluations_per_round  | int  | 6        | NLopt evaluation budget of one round of a view         |
// | step_fraction          | real | 0.1      | initial step, as a fraction of d_max                   |
// | trust_factor           | real | 2        | half-width of a round's box, in steps                  |
// | (scheduler parameters) |      |          | as for `simplex`: max_iterations, max_time_s,          |
// |                        |      |          | convergence_window, convergence_threshold,             |
// |                        |      |          | boundary_margin_m, boundary_penalty, max_views_per_set,|
// |                        |      |          | independence, relaxed_spacing_m,                       |
// |                        |      |          | reevaluated_orientation,                               |
// |                        |      |          | adapt_view_count, target_fraction, max_views,          |
// |                        |      |          | removal_threshold, adapt_interval, add_candidates,     |
// |                        |      |          | add_standoff_fraction                                  |
#include <memory>

#include "nlopt_search.h"
#include "reconplan/optimize/scheduled_optimizer.h"
#include "reconplan/plugin/plugin.h"

namespace reconplan {
namespace {

class NloptOptimizer final : public ScheduledOptimizer {
 public:
  static ParameterSchema schema() {
    ParameterSchema s;
    s.text("algorithm", "LN_SBPLX").one_of(nlopt_algorithm_names())
        .describe("NLopt local derivative-free algorithm");
    s.integer("evaluations_per_round", 6).range(1, 10000).describe("NLopt evaluation budget of one round of a view");
    s.real("step_fraction", 0.1).range(1e-4, 1.0).describe("initial step of a view's search, as a fraction of d_max");
    s.real("trust_factor", 2.0).range(0.5, 10.0).describe("half-width of a round's search box, in steps");
    add_view_scheduler_parameters(s);
    return s;
  }

  explicit NloptOptimizer(const ParameterSet& params)
      : ScheduledOptimizer(view_scheduler_options(params),
                           std::make_shared<NloptStrategy>(params.get_string("algorithm"),
                                                           static_cast<int>(params.get_int("evaluations_per_round")),
                                                           params.get_real("step_fraction"),
                                                           params.get_real("trust_factor"))) {}
};

}  // namespace
}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::Optimizer, reconplan::NloptOptimizer, "nlopt",
                        "per-view NLopt local search over position (default LN_SBPLX), shared scheduling")
