#pragma once
// The `initial_views` config section (docs/parameters.md lists its keys).
#include <cstdint>
#include <string>

#include "reconplan/config/option_schema.h"
#include "reconplan/config/parameters.h"
#include "reconplan/planning/initial_views.h"

namespace reconplan {

/// The nadir grid's keys (also the `nadir_grid` optimizer's parameters).
const OptionSchema<NadirGridOptions>& nadir_grid_option_schema();

struct InitialViewsOptions : NadirGridOptions {
  std::string pattern = "nadir_grid";  ///< nadir_grid, oblique_grid (paper Fig. 11) or uniform (nadir)
  std::uint64_t count = 0;             ///< views of oblique_grid / uniform; 0: as many as the nadir grid
};
const OptionSchema<InitialViewsOptions>& initial_views_option_schema();
ParameterSchema initial_views_schema();

/// The initial network the bound section describes over `area`, moved into `airspace` if given.
/// Inconsistent values (count with nadir_grid) are ConfigErrors at their location.
InitialNetwork make_initial_views(const ParameterSet& params, const NetworkArea& area, const Camera& camera,
                                  const Airspace* airspace = nullptr);

}  // namespace reconplan
