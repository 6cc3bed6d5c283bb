#pragma once
// The trajectory stage (§4.4, made automatic): from the ordered views and the tour's legs to
// flights. For each flight (split by battery, see flights.h) a global cubic B-spline with
// chord-length parameters is interpolated through home, the leg via-points and the views, with
// yaw (unwrapped) and gimbal pitch riding along as extra coordinates. The path is sampled at a
// fine spacing and checked against the airspace; a leg whose spline leaves it gets more
// via-points along its safe polyline and the spline is interpolated again; a leg that stays
// unsafe is flown along its polyline. An unsafe path is never returned: Error is thrown instead.
// The transits from home and back are not splined: they climb straight up above home to a safe
// transit height, fly level and descend straight to the view (never diving on the way). Heading
// and gimbal pitch change linearly along each leg from one view's to the next (no overshoot), the
// pitch within the camera's gimbal range (FlightOptions::gimbal).
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/airspace/airspace.h"
#include "reconplan/camera/view_pose.h"
#include "reconplan/tour/tour_solver.h"
#include "reconplan/trajectory/trajectory_options.h"

namespace reconplan {

struct PathSample {
  Vec3d position = Vec3d::Zero();
  double yaw_deg = 0.0;     ///< in [0, 360)
  double pitch_deg = 0.0;
  double distance_m = 0.0;  ///< along the flight path from take-off
  std::int64_t view = -1;   ///< the view taken here, -1 if none
};

enum class WaypointKind { Home, Path, View };

/// A mission waypoint: the path between consecutive waypoints is a straight, safe segment
/// within waypoint_tolerance_m of the sampled path.
struct Waypoint {
  WaypointKind kind = WaypointKind::Path;
  Vec3d position = Vec3d::Zero();
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;      ///< within the camera's gimbal range
  std::int64_t view = -1;      ///< index into the views for kind View
  double hold_s = 0.0;         ///< kind View: the stop before the photo (whole seconds, flights.h ViewHold)
  double turn_s = 0.0;         ///< kind View: the part of the hold reserved for the heading still to turn
};

struct Flight {
  std::vector<std::uint32_t> views;  ///< view indices in visit order
  std::vector<PathSample> samples;   ///< home → views → home at sample_spacing_m
  std::vector<Waypoint> waypoints;
  double distance_m = 0.0;
  double duration_s = 0.0;           ///< flights.time_model's estimate (flights.h), take-off to landing
  std::size_t images = 0;
  std::size_t routed_legs = 0;       ///< legs whose straight line was unsafe (routed around)
  std::size_t spline_rerouted_legs = 0;  ///< legs that needed extra via-points
  std::size_t polyline_legs = 0;     ///< legs flown along their polyline (last resort)
};

struct Trajectory {
  Vec3d home = Vec3d::Zero();
  double home_ground_z = 0.0;        ///< ground height at home: reference of relative altitudes
  std::vector<Flight> flights;
  double distance_m = 0.0;
  double duration_s = 0.0;
  std::size_t images = 0;
  nlohmann::json details = nlohmann::json::object();
};

/// Plans the flights for `views` visited in `tour.order` (legs from tour.legs, which may be
/// unsafe straight lines: they are routed). `airspace` may be null (no checks; tests and
/// exports of foreign plans). Throws InputError for bad input (no views, an order that is not a
/// permutation, home outside the airspace, a view unreachable within one battery) and Error if
/// the path cannot be made safe.
Trajectory plan_trajectory(const std::vector<ViewPose>& views, const TourResult& tour, const Airspace* airspace,
                           const Vec3d& home, const TrajectoryOptions& trajectory_options,
                           const FlightOptions& flight_options);

/// Readies a finished trajectory (e.g. read back from trajectory.json) for the mission writers:
/// every sample and waypoint pitch within `options.gimbal`, and a view without a hold (files from
/// before holds existed) the worst-case hold of flights.h. Returns the number of pitches clamped.
std::size_t conform_to_flight_options(Trajectory& trajectory, const FlightOptions& options);

/// trajectory.json: home, totals, and per flight the views, waypoints and samples.
nlohmann::json trajectory_to_json(const Trajectory& trajectory);
/// Throws InputError naming the missing or malformed key.
Trajectory trajectory_from_json(const nlohmann::json& json);

}  // namespace reconplan
