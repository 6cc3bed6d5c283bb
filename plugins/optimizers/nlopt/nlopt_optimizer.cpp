// Optimizer plugin `nlopt`: the scheduling of `simplex` (the shared ViewScheduler), with each
// view's position optimized per round by an NLopt derivative-free local algorithm inside a box
// around the view (clipped to the airspace bounds), the airspace as a penalty, and the
// orientation of every candidate from the backend's histogram search. NLopt is callback-driven:
// every view's round runs on a worker thread whose objective callback hands its point to the
// scheduler, so one backend call evaluates one point of every view in the set (see
// core/reconplan/optimize/callback_search.h).
#include <memory>

#include "nlopt_search.h"
#include "reconplan/optimize/scheduled_optimizer.h"
#include "reconplan/config/option_schema.h"
#include "reconplan/plugin/plugin.h"

namespace reconplan {
namespace {

class NloptOptimizer final : public ScheduledOptimizer {
 public:
  struct Options {
    std::string algorithm = "LN_SBPLX";
    int evaluations_per_round = 6;
    double step_fraction = 0.1;
    double trust_factor = 2.0;
  };
  static const OptionSchema<Options>& options_schema() {
    static const OptionSchema<Options> schema = [] {
      using O = Options;
      OptionSchema<O> s;
      s.field("algorithm", &O::algorithm).one_of(nlopt_algorithm_names()).describe("NLopt local derivative-free algorithm");
      s.field("evaluations_per_round", &O::evaluations_per_round).range(1, 10000)
          .describe("NLopt evaluation budget of one round of a view");
      s.field("step_fraction", &O::step_fraction).range(1e-4, 1.0)
          .describe("initial step of a view's search, as a fraction of d_max");
      s.field("trust_factor", &O::trust_factor).range(0.5, 10.0).describe("half-width of a round's search box, in steps");
      return s;
    }();
    return schema;
  }
  static ParameterSchema schema() {
    ParameterSchema s = options_schema().schema();
    add_view_scheduler_parameters(s);
    return s;
  }

  explicit NloptOptimizer(const ParameterSet& params)
      : ScheduledOptimizer(view_scheduler_options(params), make_strategy(options_schema().read(params))) {}

 private:
  static std::shared_ptr<const LocalSearchStrategy> make_strategy(const Options& o) {
    return std::make_shared<NloptStrategy>(o.algorithm, o.evaluations_per_round, o.step_fraction, o.trust_factor);
  }
};

}  // namespace
}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::Optimizer, reconplan::NloptOptimizer, "nlopt",
                        "per-view NLopt local search over position (default LN_SBPLX), shared scheduling")
