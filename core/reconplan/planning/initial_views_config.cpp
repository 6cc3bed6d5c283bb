#include "reconplan/planning/initial_views_config.h"

namespace reconplan {

const OptionSchema<NadirGridOptions>& nadir_grid_option_schema() {
  static const OptionSchema<NadirGridOptions> schema = [] {
    using O = NadirGridOptions;
    OptionSchema<O> s;
    s.field("altitude_m", &O::altitude_m).range(0.1, 10000.0).with_unit("m")
        .describe("altitude above the ground below each view (the airspace's ground model)");
    s.field("target_gsd_m", &O::target_gsd_m).range(0.0, 10.0).with_unit("m")
        .describe("> 0: fly at the altitude of this nadir GSD (overrides altitude_m)");
    s.field("forward_overlap", &O::forward_overlap).range(0.0, 0.99).describe("nadir grid overlap along the flight lines");
    s.field("side_overlap", &O::side_overlap).range(0.0, 0.99).describe("nadir grid overlap between flight lines");
    return s;
  }();
  return schema;
}

const OptionSchema<InitialViewsOptions>& initial_views_option_schema() {
  static const OptionSchema<InitialViewsOptions> schema = [] {
    using O = InitialViewsOptions;
    OptionSchema<O> s;
    s.field("pattern", &O::pattern).one_of({"nadir_grid", "oblique_grid", "uniform"}).describe("initial camera network");
    // 20000 views are 11 hours of flight at one image per 2 s, far beyond any survey the method
    // plans; the engine's per-view work grows faster than linearly, so a million views never finished.
    s.field("count", &O::count).range(0, 20000).describe("views of oblique_grid / uniform; 0: as many as the nadir grid");
    s.include(nadir_grid_option_schema());
    s.rule("count", [](const O& o) {
      return o.pattern == "nadir_grid" && o.count != 0
                 ? "count applies to oblique_grid and uniform; the nadir grid's size follows from altitude and "
                   "overlaps (set count: 0 or choose another pattern)"
                 : std::string();
    });
    return s;
  }();
  return schema;
}

ParameterSchema initial_views_schema() { return initial_views_option_schema().schema(); }

InitialNetwork make_initial_views(const ParameterSet& p, const NetworkArea& area, const Camera& camera,
                                  const Airspace* airspace) {
  const InitialViewsOptions o = initial_views_option_schema().read(p);
  const NadirGridOptions& grid = o;
  const std::string& pattern = o.pattern;
  const auto count = static_cast<std::size_t>(o.count);
  if (pattern == "nadir_grid") return nadir_grid(area, camera, grid, airspace);
  const double altitude = network_altitude(grid, camera);
  const std::size_t n = count > 0 ? count : nadir_grid(area, camera, grid).views.size();
  if (pattern == "oblique_grid") {
    if (n < 5) p.fail("count", "an oblique grid needs at least 5 views");
    return oblique_grid(area, n, altitude, airspace);
  }
  return uniform_nadir(area, n, altitude, airspace);
}

}  // namespace reconplan
