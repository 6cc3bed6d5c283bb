#pragma once
// The limits every airspace model of the `airspace` config section shares: the distance to keep
// from the proxy, the floor and ceiling above the ground, the growth of the footprint and the
// window of the ground's opening. Declared once here; each model's options derive from it.
#include "reconplan/config/option_schema.h"

namespace reconplan {

struct AirspaceLimits {
  double min_distance_m = 2.5;          ///< minimum distance to any surface of the proxy
  double ceiling_above_ground_m = 120;  ///< highest altitude above the ground below (common legal limit)
  double floor_above_ground_m = 2.5;    ///< lowest altitude above the ground below
  double bounds_margin_m = 10;          ///< growth of the proxy footprint
  double ground_window_m = 50;          ///< half-width of the opening window of the estimated ground
};

/// Keys, defaults, ranges and the floor-below-ceiling rule of AirspaceLimits.
const OptionSchema<AirspaceLimits>& airspace_limits_schema();

}  // namespace reconplan
