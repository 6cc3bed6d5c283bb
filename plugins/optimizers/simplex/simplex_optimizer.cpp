// Optimizer plugin `simplex` (the paper's method, §4.2): per view a downhill simplex over the 3D
// position, started from a randomly oriented regular tetrahedron around the initial view, with the
// orientation of every candidate from the backend's spherical-histogram search. Views are
// scheduled by the shared ViewScheduler (core/reconplan/optimize/view_scheduler.h): independent
// sets, one batched backend call per phase, seed-derived streams, convergence over a window.
#include <memory>
#include <string>

#include "reconplan/optimize/scheduled_optimizer.h"
#include "reconplan/optimize/simplex_search.h"
#include "reconplan/config/option_schema.h"
#include "reconplan/plugin/plugin.h"

namespace reconplan {
namespace {

class SimplexOptimizer final : public ScheduledOptimizer {
 public:
  struct Options {
    double simplex_size_fraction = 0.1;
    double min_size_fraction = 0.002;
    int steps_per_round = 1;
    SimplexStrategy::Speculation speculative_trials = SimplexStrategy::Speculation::Off;
  };
  static const OptionSchema<Options>& options_schema() {
    static const OptionSchema<Options> schema = [] {
      using O = Options;
      using Speculation = SimplexStrategy::Speculation;
      OptionSchema<O> s;
      s.field("simplex_size_fraction", &O::simplex_size_fraction).range(1e-4, 1.0)
          .describe("edge of the initial simplex around a view, as a fraction of d_max");
      s.field("min_size_fraction", &O::min_size_fraction).range(1e-6, 0.5)
          .describe("a simplex whose longest edge falls below this fraction of d_max is re-created");
      s.field("steps_per_round", &O::steps_per_round).range(1, 100)
          .describe("Nelder-Mead steps per round (1: the paper); more steps reuse the round's vertex costs");
      // Off by default: on the H100 the extra evaluations cost more than the calls saved (goth1:
      // 98 % after 3.9 s off, 5.4 s on; docs/gpu.md).
      s.field("speculative_trials", &O::speculative_trials,
              {{"auto", Speculation::Auto}, {"on", Speculation::On}, {"off", Speculation::Off}})
          .describe("evaluate a round's possible trial points together with the vertices (one backend call per round "
                    "instead of three, about 3x the evaluations); auto: on for backends preferring wide batches");
      s.rule("min_size_fraction", [](const O& o) {
        return o.min_size_fraction < o.simplex_size_fraction
                   ? std::string()
                   : "min_size_fraction must be below simplex_size_fraction (" + std::to_string(o.simplex_size_fraction) + ")";
      });
      return s;
    }();
    return schema;
  }
  static ParameterSchema schema() {
    ParameterSchema s = options_schema().schema();
    add_view_scheduler_parameters(s);
    return s;
  }

  explicit SimplexOptimizer(const ParameterSet& params)
      : ScheduledOptimizer(view_scheduler_options(params), make_strategy(options_schema().read(params))) {}

 private:
  static std::shared_ptr<const LocalSearchStrategy> make_strategy(const Options& o) {
    return std::make_shared<SimplexStrategy>(o.simplex_size_fraction, o.min_size_fraction, 1.0, o.steps_per_round,
                                             o.speculative_trials);
  }
};

}  // namespace
}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::Optimizer, reconplan::SimplexOptimizer, "simplex",
                        "per-view downhill simplex over position, orientation from histograms (Smith et al. 2018, §4.2)")
