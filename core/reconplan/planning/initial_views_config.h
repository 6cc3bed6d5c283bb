#pragma once
// The `initial_views` config section:
//
// | key             | type | default    | meaning                                                    |
// |-----------------|------|------------|------------------------------------------------------------|
// | pattern         | text | nadir_grid | nadir_grid, oblique_grid (paper Fig. 11) or uniform (nadir) |
// | count           | int  | 0          | views of oblique_grid / uniform; 0: as many as the nadir grid |
// | altitude_m      | real | 25         | above the proxy's ground                                   |
// | target_gsd_m    | real | 0          | > 0: the altitude whose nadir GSD this is (overrides altitude_m) |
// | forward_overlap | real | 0.8        | nadir grid overlap along the flight lines                  |
// | side_overlap    | real | 0.8        | nadir grid overlap between flight lines                    |
#include "reconplan/config/parameters.h"
#include "reconplan/planning/initial_views.h"

namespace reconplan {

ParameterSchema initial_views_schema();

/// The initial network the bound section describes over `area`, moved into `airspace` if given.
/// Inconsistent values (count with nadir_grid) are ConfigErrors at their location.
InitialNetwork make_initial_views(const ParameterSet& params, const NetworkArea& area, const Camera& camera,
                                  const Airspace* airspace = nullptr);

}  // namespace reconplan
