#include "reconplan/trajectory/flights.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "reconplan/util/error.h"

namespace reconplan {

FlightTimeModel FlightTimeModel::from(const FlightOptions& options) {
  FlightTimeModel m;
  m.kind = options.time_model;
  m.vehicle = options.vehicle;
  m.gimbal = options.gimbal;
  m.image_interval_s = options.image_interval_s;
  m.settle_s = options.waypoint_hold_s;
  return m;
}

double FlightTimeModel::segment_s(const Vec3d& a, const Vec3d& b, double turn_deg, double tilt_deg) const {
  if (kind == TimeModel::T1) return (b - a).norm() / vehicle.horizontal_speed_mps;
  const double horizontal = (b - a).head<2>().norm();
  const double rise = b.z() - a.z();
  double t = horizontal / vehicle.horizontal_speed_mps;
  t = std::max(t, rise >= 0.0 ? rise / vehicle.climb_speed_mps : -rise / vehicle.descent_speed_mps);
  t = std::max(t, std::abs(turn_deg) / vehicle.yaw_rate_deg_s);
  return std::max(t, std::abs(tilt_deg) / gimbal.rate_deg_s);
}

ViewHold FlightTimeModel::view_hold(double turn_deg, double tilt_deg) const {
  ViewHold h;
  h.turn_s = std::abs(turn_deg) / vehicle.yaw_rate_deg_s;
  h.tilt_s = std::abs(tilt_deg) / gimbal.rate_deg_s;
  // Sequential in the worst case (ArduPilot turns, then waits for the gimbal and the settle time).
  const double needed = settle_s + h.turn_s + h.tilt_s + kCommandMarginS;
  h.hold_s = std::ceil(std::max(image_interval_s, needed) - 1e-9);
  return h;
}

double FlightTimeModel::t1_photo_leg_s(double length_m) const {
  return std::max(image_interval_s, length_m / vehicle.horizontal_speed_mps) + settle_s;
}

double FlightTimeModel::t1_flight_s(double out_m, const std::vector<double>& legs_m, double back_m) const {
  double t = t1_transit_s(out_m) + settle_s;  // the first image is taken on arrival
  for (double leg : legs_m) t += t1_photo_leg_s(leg);
  return t + t1_transit_s(back_m);
}

FlightRanges split_into_flights(std::size_t num_views, const std::vector<double>& leg_s,
                                const std::function<double(std::size_t)>& out_s,
                                const std::function<double(std::size_t)>& back_s, double budget_s,
                                const std::function<std::string(std::size_t)>& describe_view) {
  FlightRanges ranges;
  std::size_t first = 0;
  while (first < num_views) {
    // Time from take-off until the photo at view `last - 1`.
    double until_last = out_s(first);
    const double single = until_last + back_s(first);
    if (single > budget_s) {
      throw InputError(fmt::format(
          "flights: {} cannot be reached and returned from within one battery: it needs {:.0f} s ({:.0f} s out "
          "and photo, {:.0f} s back), flights.max_flight_time_s allows {:.0f} s; raise max_flight_time_s or the "
          "vehicle's speeds, or choose a home closer to the scene",
          describe_view ? describe_view(first) : fmt::format("the view at tour position {}", first), single,
          out_s(first), back_s(first), budget_s));
    }
    std::size_t last = first + 1;
    while (last < num_views) {
      const double extended = until_last + leg_s[last - 1];
      if (extended + back_s(last) > budget_s) break;
      until_last = extended;
      ++last;
    }
    ranges.emplace_back(first, last);
    first = last;
  }
  return ranges;
}

}  // namespace reconplan
