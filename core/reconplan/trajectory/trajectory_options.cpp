#include "reconplan/trajectory/trajectory_options.h"

#include <string>

#include "reconplan/config/option_schema.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

const OptionSchema<TrajectoryOptions>& trajectory_option_schema() {
  static const OptionSchema<TrajectoryOptions> schema = [] {
    using O = TrajectoryOptions;
    OptionSchema<O> s;
    s.field("sample_spacing_m", &O::sample_spacing_m).range(0.01, 100).with_unit("m")
        .describe("spacing of the path samples checked against the airspace");
    s.field("max_reroute_iterations", &O::max_reroute_iterations).range(0, 50)
        .describe("rounds of via-point insertion for legs whose spline leaves the airspace");
    s.field("polyline_fallback", &O::polyline_fallback)
        .describe("fly legs that stay unsafe along their safe polyline instead of failing");
    s.field("route_resolution_m", &O::route_resolution_m).range(0.1, 100).with_unit("m")
        .describe("grid spacing of the router for legs whose straight line is unsafe");
    s.field("waypoint_tolerance_m", &O::waypoint_tolerance_m).range(0.01, 100).with_unit("m")
        .describe("mission waypoints follow the path within this distance");
    s.field("vertical_takeoff", &O::vertical_takeoff).describe("take off and land vertically above home");
    return s;
  }();
  return schema;
}

const OptionSchema<FlightOptions>& flight_option_schema() {
  static const OptionSchema<FlightOptions> schema = [] {
    using O = FlightOptions;
    OptionSchema<O> s;
    s.field("max_flight_time_s", &O::max_flight_time_s).range(10, 36000).with_unit("s")
        .describe("battery: the longest flight, take-off to landing (§6.3: 8 minutes)");
    s.field("image_interval_s", &O::image_interval_s).range(0, 600).with_unit("s")
        .describe("the camera needs this long between two images");
    s.preset("vehicle", [](O& o) -> VehicleLimits& { return o.vehicle; }, VehicleLimits{}.name, vehicle_preset)
        .one_of(vehicle_preset_names())
        .describe("vehicle preset: horizontal, climb and descent speeds and yaw rate (the keys below override it)");
    // Given keys override the preset's speeds; the documented defaults are those of `generic`.
    s.field("max_speed_mps", [](O& o) -> double& { return o.vehicle.horizontal_speed_mps; }).if_given()
        .range(0.1, 50).with_unit("m/s").describe("horizontal speed (default: the vehicle preset's)");
    s.field("climb_speed_mps", [](O& o) -> double& { return o.vehicle.climb_speed_mps; }).if_given()
        .range(0.1, 20).with_unit("m/s").describe("climb speed (default: the vehicle preset's)");
    s.field("descent_speed_mps", [](O& o) -> double& { return o.vehicle.descent_speed_mps; }).if_given()
        .range(0.1, 20).with_unit("m/s").describe("descent speed (default: the vehicle preset's)");
    s.field("yaw_rate_deg_s", [](O& o) -> double& { return o.vehicle.yaw_rate_deg_s; }).if_given()
        .range(1, 720).with_unit("deg/s").describe("heading turn rate (default: the vehicle preset's)");
    s.field("time_model", &O::time_model, {{"vehicle", TimeModel::Vehicle}, {"t1", TimeModel::T1}})
        .describe("flight time: vehicle (speeds, climb, descent, turns, holds) or t1 (the paper's)");
    s.field("waypoint_hold_s", &O::waypoint_hold_s).range(0, 600).with_unit("s")
        .describe("settle time: hover still at each view before the photo");
    s.field("acceptance_radius_m", &O::acceptance_radius_m).range(0.1, 20).with_unit("m")
        .describe("mission waypoints count as reached within this distance");
    return s;
  }();
  return schema;
}

}  // namespace

void TrajectoryOptions::check() const { trajectory_option_schema().check(*this, "trajectory"); }

ParameterSchema TrajectoryOptions::schema() { return trajectory_option_schema().schema(); }

TrajectoryOptions TrajectoryOptions::from_config(const ConfigNode& section) {
  return trajectory_option_schema().bind(section, "trajectory");
}

void FlightOptions::check() const {
  flight_option_schema().check(*this, "flights");
  vehicle.check();
  gimbal.check();
  if (home && !home->allFinite()) throw ConfigError("flights.home must be finite");
}

ParameterSchema FlightOptions::schema() { return flight_option_schema().schema(); }

FlightOptions FlightOptions::from_config(const ConfigNode& section) {
  FlightOptions o = flight_option_schema().bind(section, "flights", {"home"});
  if (const ConfigNode* home = section.is_map() ? section.find("home") : nullptr) {
    if (home->is_scalar() && home->text() == "auto") {
      o.home.reset();
    } else if (home->is_sequence() && home->items().size() == 3) {
      o.home = Vec3d(home->items()[0].as_double(), home->items()[1].as_double(), home->items()[2].as_double());
    } else {
      throw ConfigError(home->location().str() +
                        ": flights.home must be 'auto' or a list of three numbers [x, y, z] (ENU metres)");
    }
  }
  o.check();
  return o;
}

}  // namespace reconplan
