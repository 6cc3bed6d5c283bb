// Parameters of the ViewScheduler, shared by every optimizer plugin that uses it.
#include <string>

#include "reconplan/config/option_schema.h"
#include "reconplan/optimize/view_scheduler.h"

namespace reconplan {
namespace {

const OptionSchema<ViewSchedulerOptions>& view_scheduler_option_schema() {
  static const OptionSchema<ViewSchedulerOptions> schema = [] {
    using O = ViewSchedulerOptions;
    OptionSchema<O> s;
    s.field("max_iterations", &O::max_iterations).min(0).describe("views optimized before stopping; 0 = no limit");
    s.field("max_time_s", &O::max_time_s).min(0).with_unit("s").describe("wall time limit of the optimization; 0 = none");
    s.field("convergence_window", &O::convergence_window).min(1)
        .describe("K: stop when the gain of the last K iterations is below convergence_threshold * O");
    s.field("convergence_threshold", &O::convergence_threshold).min(0)
        .describe("relative gain over the window that counts as converged");
    s.field("boundary_margin_m", &O::boundary_margin_m).min(0).with_unit("m")
        .describe("candidates closer than this to the airspace boundary are penalised");
    s.field("boundary_penalty", &O::boundary_penalty).range(0, 1).describe("share of a candidate's gain lost at the boundary");
    s.field("max_views_per_set", &O::max_views_per_set).min(0)
        .describe("cap on views optimized together; 0 = all independent ones");
    s.field("independence", &O::independence,
            {{"auto", Independence::Auto}, {"exact", Independence::Exact}, {"relaxed", Independence::Relaxed}})
        .describe("views optimized together: exact (disjoint candidate samples), relaxed (at least "
                  "relaxed_spacing_m apart: wide GPU batches), auto (relaxed on backends that prefer wide batches)");
    s.field("relaxed_spacing_m", &O::relaxed_spacing_m).min(0).with_unit("m")
        .describe("least distance between views of a relaxed set; 0 = half the heuristic's d_max");
    // auto keeps on cuda: goth1 on the H100 converged in 7.2 s at O 115.6, against 7.9 s, O 126.3 with search.
    s.field("reevaluated_orientation", &O::reevaluated_orientation,
            {{"auto", ReevaluatedOrientation::Auto},
             {"search", ReevaluatedOrientation::Search},
             {"keep", ReevaluatedOrientation::Keep}})
        .describe("a point evaluated in the view's previous round (a simplex vertex) is re-evaluated with its "
                  "orientation searched again (search) or with the orientation found then (keep: one frustum "
                  "instead of a search); auto: keep on backends that prefer wide batches (cuda)");
    s.field("adapt_view_count", &O::adapt_view_count)
        .describe("remove negligible views and add views where samples stay below h_max (§6.6)");
    // (0, 1] as check() had it: the schema's old [0, 1] let 0 through to a later error.
    s.field("target_fraction", &O::target_fraction).above(0).max(1)
        .describe("adaptation adds views until this fraction of samples has h >= h_max");
    s.field("max_views", &O::max_views).min(0).describe("view budget of the adaptation; 0 = twice the initial count");
    s.field("removal_threshold", &O::removal_threshold).min(0)
        .describe("a view whose removal raises O by less than this is removed (adaptation)");
    s.field("adapt_interval", &O::adapt_interval).min(0).describe("iterations between adaptations; 0 = the view count");
    s.field("add_candidates", &O::add_candidates).range(1, 100000).describe("candidate views evaluated per addition batch");
    s.field("add_standoff_fraction", &O::add_standoff_fraction).range(0.01, 1)
        .describe("distance of an added candidate from its deficient sample, as a fraction of d_max");
    return s;
  }();
  return schema;
}

}  // namespace

void ViewSchedulerOptions::check() const { view_scheduler_option_schema().check(*this, "optimizer"); }

void add_view_scheduler_parameters(ParameterSchema& s) {
  for (const ParamSpec& spec : view_scheduler_option_schema().schema().specs()) s.append(spec);
}

ViewSchedulerOptions view_scheduler_options(const ParameterSet& p) { return view_scheduler_option_schema().read(p); }

}  // namespace reconplan
