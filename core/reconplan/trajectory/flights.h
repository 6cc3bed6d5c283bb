#pragma once
// The flight-time model and the split of the tour into flights by battery.
//
// Two models (flights.time_model):
//  - `vehicle` (default): a straight piece of path takes the longest of its horizontal length at
//    the horizontal speed, its climb at the climb speed (or its descent at the descent speed), its
//    heading change at the yaw rate and its gimbal-pitch change at the gimbal rate; at every view
//    the vehicle stops for the view's hold (view_hold below), which is what the missions command.
//  - `t1`: the paper's (§6.3, after Roberts et al. 2017): between two images the drone needs at
//    least the image interval and at least the leg length at the maximum speed; transits are flown
//    at the maximum speed; waypoint_hold_s is added per image. It ignores climbs, descents and
//    turns and underestimates real flights; kept to reproduce the paper's figures.
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "reconplan/geometry/types.h"
#include "reconplan/trajectory/trajectory_options.h"

namespace reconplan {

/// Time the autopilot's mission logic needs beyond the manoeuvres themselves, added to every hold:
/// ArduPilot starts one DO item per mission update (10 Hz or more), and the photo at a view is the
/// fourth, so about 0.5 s go by on top of the turn, tilt and settle time before it is taken.
inline constexpr double kCommandMarginS = 1.0;

/// The stop at a view, as the missions command it.
struct ViewHold {
  double turn_s = 0.0;  ///< worst case for the heading still to turn on arrival, at the yaw rate
  double tilt_s = 0.0;  ///< worst case for the gimbal pitch still to move, at the gimbal rate
  double hold_s = 0.0;  ///< whole seconds (ArduCopter reads whole seconds): settle, turn, tilt, margin
};

struct FlightTimeModel {
  TimeModel kind = TimeModel::Vehicle;
  VehicleLimits vehicle;
  Gimbal gimbal;
  double image_interval_s = 2.0;
  double settle_s = 1.0;  ///< hover still at a view before the photo

  static FlightTimeModel from(const FlightOptions& options);

  /// A straight piece a → b while the heading turns by `turn_deg` and the gimbal by `tilt_deg`.
  double segment_s(const Vec3d& a, const Vec3d& b, double turn_deg = 0.0, double tilt_deg = 0.0) const;
  /// The hold at a view where up to `turn_deg` of heading and `tilt_deg` of gimbal pitch may be
  /// left on arrival. At least the image interval, so two photos are never closer than that.
  ViewHold view_hold(double turn_deg, double tilt_deg) const;

  // The paper's t1, from lengths.
  double t1_transit_s(double length_m) const { return length_m / vehicle.horizontal_speed_mps; }
  double t1_photo_leg_s(double length_m) const;
  /// Take-off → out → views → back → landing, for legs between consecutive views `legs_m`.
  double t1_flight_s(double out_m, const std::vector<double>& legs_m, double back_m) const;
};

/// Half-open ranges [first, last) of positions in the visit order, one per flight.
using FlightRanges = std::vector<std::pair<std::size_t, std::size_t>>;

/// Greedy split of `num_views` views (in visit order): each flight takes views while the flight
/// fits into `budget_s`. `leg_s[i]`: from the photo at view i to the photo at view i+1;
/// `out_s(i)`: take-off to the photo at view i; `back_s(i)`: from the photo at view i to landing.
/// Throws InputError naming the view (`describe_view(i)`, e.g. "view 17 at (x, y, z)") if a single
/// view does not fit.
FlightRanges split_into_flights(std::size_t num_views, const std::vector<double>& leg_s,
                                const std::function<double(std::size_t)>& out_s,
                                const std::function<double(std::size_t)>& back_s, double budget_s,
                                const std::function<std::string(std::size_t)>& describe_view = {});

}  // namespace reconplan
