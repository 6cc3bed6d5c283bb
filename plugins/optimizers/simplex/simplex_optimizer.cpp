// Optimizer plugin `simplex` (the paper's method, §4.2): per view a downhill simplex over the 3D
// position, started from a randomly oriented regular tetrahedron around the initial view, with the
// orientation of every candidate from the backend's spherical-histogram search. Views are
// scheduled by the shared ViewScheduler (core/reconplan/optimize/view_scheduler.h): independent
// sets, one batched backend call per phase, seed-derived streams, convergence over a window.
//
// | parameter              | type | default | meaning                                                 |
// |------------------------|------|---------|---------------------------------------------------------|
// | simplex_size_fraction  | real | 0.1     | edge of the initial simplex, as a fraction of d_max     |
// | min_size_fraction      | real | 0.002   | a simplex collapsed below this (· d_max) is re-created  |
// | steps_per_round        | int  | 1       | Nelder-Mead steps per round (1: the paper's schedule;   |
// |                        |      |         | more reuse the round's vertex costs, fewer evaluations  |
// |                        |      |         | per step; 3 helped on goth1-like, not on town-small)    |
// | speculative_trials     | text | off     | ask each round's possible trial points with the vertices|
// |                        |      |         | in one backend call (same steps, ~3x the evaluations,   |
// |                        |      |         | a third of the calls): on, off, auto (on for backends   |
// |                        |      |         | that prefer wide batches). Off by default: on the H100  |
// |                        |      |         | the evaluations cost more than the calls saved          |
// |                        |      |         | (goth1: 98 % after 3.9 s off, 5.4 s on; docs/gpu.md)    |
// | max_iterations         | int  | 0       | views optimized before stopping; 0 = no limit           |
// | max_time_s             | real | 0       | wall time limit; 0 = none                               |
// | convergence_window     | int  | 100     | K: iterations over which the gain is summed             |
// | convergence_threshold  | real | 0.001   | stop when gain(last K) < threshold · O                  |
// | boundary_margin_m      | real | 2.5     | candidates closer to the airspace boundary are penalised|
// | boundary_penalty       | real | 0.5     | share of a candidate's gain lost at the boundary        |
// | max_views_per_set      | int  | 0       | cap on views optimized together; 0 = all independent    |
// | independence           | text | auto    | which views share a round: exact (disjoint candidate    |
// |                        |      |         | samples), relaxed (≥ relaxed_spacing_m apart, judged in |
// |                        |      |         | place: wide GPU batches), auto (relaxed on cuda)        |
// | relaxed_spacing_m      | real | 0       | least distance in a relaxed set; 0 = d_max / 2          |
// | reevaluated_orientation| text | auto    | vertices asked again keep the orientation found in the  |
// |                        |      |         | last round (keep) or search it again (search); auto:    |
// |                        |      |         | keep on cuda (goth1, H100: converged 7.2 s, O 115.6,    |
// |                        |      |         | against 7.9 s, O 126.3 with search)                     |
// | adapt_view_count       | bool | false   | remove negligible / add needed views (§6.6)             |
// | target_fraction        | real | 0.95    | adaptation target: fraction of samples with h ≥ h_max   |
// | max_views              | int  | 0       | view budget of the adaptation; 0 = 2 × initial count    |
// | removal_threshold      | real | 1       | views whose removal raises O less than this are removed |
// | adapt_interval         | int  | 0       | iterations between adaptations; 0 = the view count      |
// | add_candidates         | int  | 32      | candidate views per addition batch                      |
// | add_standoff_fraction  | real | 0.5     | candidate distance from a deficient sample, · d_max     |
#include <memory>
#include <string>

#include "reconplan/optimize/scheduled_optimizer.h"
#include "reconplan/optimize/simplex_search.h"
#include "reconplan/plugin/plugin.h"

namespace reconplan {
namespace {

class SimplexOptimizer final : public ScheduledOptimizer {
 public:
  static ParameterSchema schema() {
    ParameterSchema s;
    s.real("simplex_size_fraction", 0.1).range(1e-4, 1.0)
        .describe("edge of the initial simplex around a view, as a fraction of d_max");
    s.real("min_size_fraction", 0.002).range(1e-6, 0.5)
        .describe("a simplex whose longest edge falls below this fraction of d_max is re-created");
    s.integer("steps_per_round", 1).range(1, 100)
        .describe("Nelder-Mead steps per round (1: the paper); more steps reuse the round's vertex costs");
    s.text("speculative_trials", "off").one_of({"auto", "on", "off"})
        .describe("evaluate a round's possible trial points together with the vertices (one backend call per round "
                  "instead of three, about 3x the evaluations); auto: on for backends preferring wide batches");
    add_view_scheduler_parameters(s);
    return s;
  }

  explicit SimplexOptimizer(const ParameterSet& params)
      : ScheduledOptimizer(view_scheduler_options(params), make_strategy(params)) {}

 private:
  static std::shared_ptr<const LocalSearchStrategy> make_strategy(const ParameterSet& params) {
    const double initial = params.get_real("simplex_size_fraction");
    const double minimum = params.get_real("min_size_fraction");
    if (minimum >= initial) {
      params.fail("min_size_fraction", "min_size_fraction must be below simplex_size_fraction (" +
                                           std::to_string(initial) + ")");
    }
    const std::string speculation = params.get_string("speculative_trials");
    const auto mode = speculation == "on"    ? SimplexStrategy::Speculation::On
                      : speculation == "off" ? SimplexStrategy::Speculation::Off
                                             : SimplexStrategy::Speculation::Auto;
    return std::make_shared<SimplexStrategy>(initial, minimum, 1.0, static_cast<int>(params.get_int("steps_per_round")),
                                             mode);
  }
};

}  // namespace
}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::Optimizer, reconplan::SimplexOptimizer, "simplex",
                        "per-view downhill simplex over position, orientation from histograms (Smith et al. 2018, §4.2)")
