#include "reconplan/airspace/airspace_limits.h"

#include <string>

namespace reconplan {

const OptionSchema<AirspaceLimits>& airspace_limits_schema() {
  static const OptionSchema<AirspaceLimits> schema = [] {
    using O = AirspaceLimits;
    OptionSchema<O> s;
    s.field("min_distance_m", &O::min_distance_m)
        .range(0.0, 1000.0)
        .with_unit("m")
        .describe("minimum distance to any surface of the proxy (height_map: radius of the dilation ball)");
    s.field("ceiling_above_ground_m", &O::ceiling_above_ground_m)
        .range(0.0, 10000.0)
        .with_unit("m")
        .describe("highest flight altitude above the ground below");
    s.field("floor_above_ground_m", &O::floor_above_ground_m)
        .range(0.0, 10000.0)
        .with_unit("m")
        .describe("lowest flight altitude above the ground below");
    s.field("bounds_margin_m", &O::bounds_margin_m)
        .range(0.0, 100000.0)
        .with_unit("m")
        .describe("how far the airspace extends beyond the scene's footprint");
    s.field("ground_window_m", &O::ground_window_m)
        .range(0.0, 100000.0)
        .with_unit("m")
        .describe(
            "the ground below the drone (floor, ceiling) is the top surface with everything narrower than "
            "twice this removed (morphological opening); 0: the top surface itself");
    s.rule("ceiling_above_ground_m", [](const O& o) {
      return o.ceiling_above_ground_m > o.floor_above_ground_m
                 ? std::string()
                 : "ceiling_above_ground_m (" + std::to_string(o.ceiling_above_ground_m) +
                       ") must be above floor_above_ground_m (" + std::to_string(o.floor_above_ground_m) + ")";
    });
    return s;
  }();
  return schema;
}

}  // namespace reconplan
