#include "reconplan/planning/initial_views_config.h"

namespace reconplan {

ParameterSchema initial_views_schema() {
  ParameterSchema s;
  s.text("pattern", "nadir_grid").one_of({"nadir_grid", "oblique_grid", "uniform"}).describe("initial camera network");
  // 20000 views are 11 hours of flight at one image per 2 s, far beyond any survey the method
  // plans; the engine's per-view work grows faster than linearly, so a million views never finished.
  s.integer("count", 0).range(0, 20000).describe("views of oblique_grid / uniform; 0: as many as the nadir grid");
  s.real("altitude_m", 25.0).range(0.1, 10000.0).with_unit("m").describe("altitude above the ground below each view (the airspace's ground model)");
  s.real("target_gsd_m", 0.0).range(0.0, 10.0).with_unit("m").describe("> 0: fly at the altitude of this nadir GSD");
  s.real("forward_overlap", 0.8).range(0.0, 0.99).describe("nadir grid overlap along the flight lines");
  s.real("side_overlap", 0.8).range(0.0, 0.99).describe("nadir grid overlap between flight lines");
  return s;
}

InitialNetwork make_initial_views(const ParameterSet& p, const NetworkArea& area, const Camera& camera,
                                  const Airspace* airspace) {
  NadirGridOptions grid;
  grid.altitude_m = p.get_real("altitude_m");
  grid.target_gsd_m = p.get_real("target_gsd_m");
  grid.forward_overlap = p.get_real("forward_overlap");
  grid.side_overlap = p.get_real("side_overlap");
  const std::string& pattern = p.get_string("pattern");
  const auto count = static_cast<std::size_t>(p.get_int("count"));
  if (pattern == "nadir_grid") {
    if (count != 0) {
      p.fail("count", "count applies to oblique_grid and uniform; the nadir grid's size follows from altitude and "
                      "overlaps (set count: 0 or choose another pattern)");
    }
    return nadir_grid(area, camera, grid, airspace);
  }
  const double altitude = network_altitude(grid, camera);
  const std::size_t n = count > 0 ? count : nadir_grid(area, camera, grid).views.size();
  if (pattern == "oblique_grid") {
    if (n < 5) p.fail("count", "an oblique grid needs at least 5 views");
    return oblique_grid(area, n, altitude, airspace);
  }
  return uniform_nadir(area, n, altitude, airspace);
}

}  // namespace reconplan
