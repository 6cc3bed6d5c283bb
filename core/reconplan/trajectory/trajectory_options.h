#pragma once
// Options of the trajectory stage (config section `trajectory`) and of the flight split
// (`flights`); their keys, defaults and ranges are declared once in trajectory_options.cpp and
// listed in docs/parameters.md. flights.home is `auto` or [x, y, z] in ENU metres. The gimbal
// (pitch range, tilt rate) is the camera's: callers copy it into FlightOptions::gimbal.
#include <optional>

#include "reconplan/camera/gimbal.h"
#include "reconplan/config/config_node.h"
#include "reconplan/config/parameters.h"
#include "reconplan/geometry/types.h"
#include "reconplan/trajectory/vehicle.h"

namespace reconplan {

struct TrajectoryOptions {
  /// Spacing of the samples at which the path is checked against the airspace (and written).
  double sample_spacing_m = 0.5;
  /// Rounds of inserting via-points into legs whose spline leaves the airspace.
  int max_reroute_iterations = 6;
  /// After those rounds, fly the remaining unsafe legs along their (safe) polyline.
  bool polyline_fallback = true;
  /// Grid spacing of the router for legs whose straight line is unsafe.
  double route_resolution_m = 2.0;
  /// Mission waypoints follow the sampled path within this distance (Douglas-Peucker).
  double waypoint_tolerance_m = 1.0;
  /// Take off and land vertically above home (when that column is safe).
  bool vertical_takeoff = true;

  /// Throws ConfigError naming the bad field (ranges from the schema).
  void check() const;
  static ParameterSchema schema();
  /// Binds the `trajectory` section (null: defaults).
  static TrajectoryOptions from_config(const ConfigNode& section);
};

enum class TimeModel { Vehicle, T1 };  ///< see flights.h

struct FlightOptions {
  double max_flight_time_s = 480.0;  ///< battery: the longest flight, take-off to landing
  double image_interval_s = 2.0;     ///< the camera needs this long between images
  VehicleLimits vehicle;             ///< speeds and yaw rate (flights.vehicle and its overrides)
  TimeModel time_model = TimeModel::Vehicle;
  double waypoint_hold_s = 1.0;      ///< settle: hover still at each view before the photo
  double acceptance_radius_m = 0.5;  ///< a mission waypoint counts as reached within this distance
  Gimbal gimbal;                     ///< the camera's gimbal (not a flights key; set by the caller)
  std::optional<Vec3d> home;         ///< none: automatic (see auto_home)

  void check() const;
  /// The scalar parameters (home is parsed separately: `auto` or a list of three numbers).
  static ParameterSchema schema();
  /// Binds the `flights` section (null: defaults). Errors point at the file position.
  static FlightOptions from_config(const ConfigNode& section);
};

}  // namespace reconplan
