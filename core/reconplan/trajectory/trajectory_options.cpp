#include "reconplan/trajectory/trajectory_options.h"

#include <cmath>
#include <string>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

void require_positive(double value, const char* section, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw ConfigError(std::string(section) + "." + name + " must be a positive number, got " + std::to_string(value));
  }
}

}  // namespace

void TrajectoryOptions::check() const {
  require_positive(sample_spacing_m, "trajectory", "sample_spacing_m");
  require_positive(route_resolution_m, "trajectory", "route_resolution_m");
  require_positive(waypoint_tolerance_m, "trajectory", "waypoint_tolerance_m");
  if (max_reroute_iterations < 0) {
    throw ConfigError("trajectory.max_reroute_iterations must be >= 0, got " + std::to_string(max_reroute_iterations));
  }
}

ParameterSchema TrajectoryOptions::schema() {
  const TrajectoryOptions d;
  ParameterSchema s;
  s.real("sample_spacing_m", d.sample_spacing_m).range(0.01, 100).with_unit("m")
      .describe("spacing of the path samples checked against the airspace");
  s.integer("max_reroute_iterations", d.max_reroute_iterations).range(0, 50)
      .describe("rounds of via-point insertion for legs whose spline leaves the airspace");
  s.boolean("polyline_fallback", d.polyline_fallback)
      .describe("fly legs that stay unsafe along their safe polyline instead of failing");
  s.real("route_resolution_m", d.route_resolution_m).range(0.1, 100).with_unit("m")
      .describe("grid spacing of the router for legs whose straight line is unsafe");
  s.real("waypoint_tolerance_m", d.waypoint_tolerance_m).range(0.01, 100).with_unit("m")
      .describe("mission waypoints follow the path within this distance");
  s.boolean("vertical_takeoff", d.vertical_takeoff).describe("take off and land vertically above home");
  return s;
}

TrajectoryOptions TrajectoryOptions::from_config(const ConfigNode& section) {
  const ParameterSet p = bind_parameters(schema(), section, "trajectory");
  TrajectoryOptions o;
  o.sample_spacing_m = p.get_real("sample_spacing_m");
  o.max_reroute_iterations = static_cast<int>(p.get_int("max_reroute_iterations"));
  o.polyline_fallback = p.get_bool("polyline_fallback");
  o.route_resolution_m = p.get_real("route_resolution_m");
  o.waypoint_tolerance_m = p.get_real("waypoint_tolerance_m");
  o.vertical_takeoff = p.get_bool("vertical_takeoff");
  o.check();
  return o;
}

void FlightOptions::check() const {
  require_positive(max_flight_time_s, "flights", "max_flight_time_s");
  require_positive(acceptance_radius_m, "flights", "acceptance_radius_m");
  vehicle.check();
  gimbal.check();
  if (!(image_interval_s >= 0.0) || !std::isfinite(image_interval_s)) {
    throw ConfigError("flights.image_interval_s must be >= 0, got " + std::to_string(image_interval_s));
  }
  if (!(waypoint_hold_s >= 0.0) || !std::isfinite(waypoint_hold_s)) {
    throw ConfigError("flights.waypoint_hold_s must be >= 0, got " + std::to_string(waypoint_hold_s));
  }
  if (home && !home->allFinite()) throw ConfigError("flights.home must be finite");
}

ParameterSchema FlightOptions::schema() {
  const FlightOptions d;
  const VehicleLimits& v = d.vehicle;
  ParameterSchema s;
  s.real("max_flight_time_s", d.max_flight_time_s).range(10, 36000).with_unit("s")
      .describe("battery: the longest flight, take-off to landing (§6.3: 8 minutes)");
  s.real("image_interval_s", d.image_interval_s).range(0, 600).with_unit("s")
      .describe("the camera needs this long between two images");
  s.text("vehicle", v.name).one_of(vehicle_preset_names())
      .describe("vehicle preset: horizontal, climb and descent speeds and yaw rate (the keys below override it)");
  s.real("max_speed_mps", v.horizontal_speed_mps).range(0.1, 50).with_unit("m/s")
      .describe("horizontal speed (default: the vehicle preset's)");
  s.real("climb_speed_mps", v.climb_speed_mps).range(0.1, 20).with_unit("m/s")
      .describe("climb speed (default: the vehicle preset's)");
  s.real("descent_speed_mps", v.descent_speed_mps).range(0.1, 20).with_unit("m/s")
      .describe("descent speed (default: the vehicle preset's)");
  s.real("yaw_rate_deg_s", v.yaw_rate_deg_s).range(1, 720).with_unit("deg/s")
      .describe("heading turn rate (default: the vehicle preset's)");
  s.text("time_model", "vehicle").one_of({"vehicle", "t1"})
      .describe("flight time: vehicle (speeds, climb, descent, turns, holds) or t1 (the paper's)");
  s.real("waypoint_hold_s", d.waypoint_hold_s).range(0, 600).with_unit("s")
      .describe("settle time: hover still at each view before the photo");
  s.real("acceptance_radius_m", d.acceptance_radius_m).range(0.1, 20).with_unit("m")
      .describe("mission waypoints count as reached within this distance");
  return s;
}

FlightOptions FlightOptions::from_config(const ConfigNode& section) {
  const ParameterSet p = bind_parameters(schema(), section, "flights", {"home"});
  FlightOptions o;
  o.max_flight_time_s = p.get_real("max_flight_time_s");
  o.image_interval_s = p.get_real("image_interval_s");
  o.vehicle = vehicle_preset(p.get_string("vehicle"));
  // A value given in the config overrides the preset's; the schema's defaults are generic's.
  auto override_real = [&](const char* name, double& field) {
    if (p.was_given(name)) field = p.get_real(name);
  };
  override_real("max_speed_mps", o.vehicle.horizontal_speed_mps);
  override_real("climb_speed_mps", o.vehicle.climb_speed_mps);
  override_real("descent_speed_mps", o.vehicle.descent_speed_mps);
  override_real("yaw_rate_deg_s", o.vehicle.yaw_rate_deg_s);
  o.time_model = p.get_string("time_model") == "t1" ? TimeModel::T1 : TimeModel::Vehicle;
  o.waypoint_hold_s = p.get_real("waypoint_hold_s");
  o.acceptance_radius_m = p.get_real("acceptance_radius_m");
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
