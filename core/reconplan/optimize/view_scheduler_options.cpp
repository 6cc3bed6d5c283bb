// Parameters of the ViewScheduler, shared by every optimizer plugin that uses it.
#include <cmath>
#include <string>

#include "reconplan/optimize/view_scheduler.h"
#include "reconplan/util/error.h"

namespace reconplan {

void ViewSchedulerOptions::check() const {
  auto fail = [](const std::string& field, const std::string& why) {
    throw ConfigError("optimizer: " + field + " " + why);
  };
  if (!std::isfinite(max_time_s) || max_time_s < 0) fail("max_time_s", "must be >= 0 (0 = no limit)");
  if (convergence_window == 0) fail("convergence_window", "must be >= 1");
  if (!std::isfinite(convergence_threshold) || convergence_threshold < 0) fail("convergence_threshold", "must be >= 0");
  if (!std::isfinite(relaxed_spacing_m) || relaxed_spacing_m < 0) fail("relaxed_spacing_m", "must be >= 0 (0 = d_max / 2)");
  if (!std::isfinite(boundary_margin_m) || boundary_margin_m < 0) fail("boundary_margin_m", "must be >= 0");
  if (!(boundary_penalty >= 0 && boundary_penalty <= 1)) fail("boundary_penalty", "must lie in [0, 1]");
  if (!(target_fraction > 0 && target_fraction <= 1)) fail("target_fraction", "must lie in (0, 1]");
  if (!std::isfinite(removal_threshold) || removal_threshold < 0) fail("removal_threshold", "must be >= 0");
  if (add_candidates == 0) fail("add_candidates", "must be >= 1");
  if (!(add_standoff_fraction > 0 && add_standoff_fraction <= 1)) fail("add_standoff_fraction", "must lie in (0, 1]");
}

void add_view_scheduler_parameters(ParameterSchema& s) {
  s.integer("max_iterations", 0).min(0).describe("views optimized before stopping; 0 = no limit");
  s.real("max_time_s", 0.0).min(0).with_unit("s").describe("wall time limit of the optimization; 0 = none");
  s.integer("convergence_window", 100).min(1)
      .describe("K: stop when the gain of the last K iterations is below convergence_threshold * O");
  s.real("convergence_threshold", 1e-3).min(0).describe("relative gain over the window that counts as converged");
  s.real("boundary_margin_m", 2.5).min(0).with_unit("m")
      .describe("candidates closer than this to the airspace boundary are penalised");
  s.real("boundary_penalty", 0.5).range(0, 1).describe("share of a candidate's gain lost at the boundary");
  s.integer("max_views_per_set", 0).min(0).describe("cap on views optimized together; 0 = all independent ones");
  s.text("independence", "auto").one_of({"auto", "exact", "relaxed"})
      .describe("views optimized together: exact (disjoint candidate samples), relaxed (at least "
                "relaxed_spacing_m apart: wide GPU batches), auto (relaxed on backends that prefer wide batches)");
  s.real("relaxed_spacing_m", 0.0).min(0).with_unit("m")
      .describe("least distance between views of a relaxed set; 0 = half the heuristic's d_max");
  s.text("reevaluated_orientation", "auto").one_of({"auto", "search", "keep"})
      .describe("a point evaluated in the view's previous round (a simplex vertex) is re-evaluated with its "
                "orientation searched again (search) or with the orientation found then (keep: one frustum "
                "instead of a search); auto: keep on backends that prefer wide batches (cuda)");
  s.boolean("adapt_view_count", false)
      .describe("remove negligible views and add views where samples stay below h_max (§6.6)");
  s.real("target_fraction", 0.95).range(0, 1)
      .describe("adaptation adds views until this fraction of samples has h >= h_max");
  s.integer("max_views", 0).min(0).describe("view budget of the adaptation; 0 = twice the initial count");
  s.real("removal_threshold", 1.0).min(0)
      .describe("a view whose removal raises O by less than this is removed (adaptation)");
  s.integer("adapt_interval", 0).min(0).describe("iterations between adaptations; 0 = the view count");
  s.integer("add_candidates", 32).range(1, 100000).describe("candidate views evaluated per addition batch");
  s.real("add_standoff_fraction", 0.5).range(0.01, 1)
      .describe("distance of an added candidate from its deficient sample, as a fraction of d_max");
}

ViewSchedulerOptions view_scheduler_options(const ParameterSet& p) {
  ViewSchedulerOptions o;
  o.max_iterations = static_cast<std::uint64_t>(p.get_int("max_iterations"));
  o.max_time_s = p.get_real("max_time_s");
  o.convergence_window = static_cast<std::uint64_t>(p.get_int("convergence_window"));
  o.convergence_threshold = p.get_real("convergence_threshold");
  o.boundary_margin_m = p.get_real("boundary_margin_m");
  o.boundary_penalty = p.get_real("boundary_penalty");
  o.max_views_per_set = static_cast<std::uint64_t>(p.get_int("max_views_per_set"));
  const std::string independence = p.get_string("independence");
  o.independence = independence == "exact"     ? Independence::Exact
                   : independence == "relaxed" ? Independence::Relaxed
                                               : Independence::Auto;
  o.relaxed_spacing_m = p.get_real("relaxed_spacing_m");
  const std::string reevaluated = p.get_string("reevaluated_orientation");
  o.reevaluated_orientation = reevaluated == "keep"     ? ReevaluatedOrientation::Keep
                              : reevaluated == "search" ? ReevaluatedOrientation::Search
                                                        : ReevaluatedOrientation::Auto;
  o.adapt_view_count = p.get_bool("adapt_view_count");
  o.target_fraction = p.get_real("target_fraction");
  o.max_views = static_cast<std::uint64_t>(p.get_int("max_views"));
  o.removal_threshold = p.get_real("removal_threshold");
  o.adapt_interval = static_cast<std::uint64_t>(p.get_int("adapt_interval"));
  o.add_candidates = static_cast<std::uint64_t>(p.get_int("add_candidates"));
  o.add_standoff_fraction = p.get_real("add_standoff_fraction");
  if (o.target_fraction <= 0.0) p.fail("target_fraction", "target_fraction must be > 0");
  o.check();
  return o;
}

}  // namespace reconplan
