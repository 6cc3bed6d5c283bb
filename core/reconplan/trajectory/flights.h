#pragma once
// The flight time model and the split of the tour into flights by battery. The time model is the
// paper's t1 (§6.3, after Roberts et al. 2017): between two images the drone needs at least the
// image interval and at least the leg length at the maximum speed; transits from home to the
// first view and from the last view back are flown at the maximum speed.
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "reconplan/trajectory/trajectory_options.h"

namespace reconplan {

struct FlightTimeModel {
  double image_interval_s = 2.0;
  double max_speed_mps = 5.0;
  double hold_s = 0.0;

  static FlightTimeModel from(const FlightOptions& options) {
    return {options.image_interval_s, options.max_speed_mps, options.waypoint_hold_s};
  }
  double transit_s(double length_m) const { return length_m / max_speed_mps; }
  /// From one image to the next (the leg between two views), hold at the arrival included.
  double photo_leg_s(double length_m) const { return std::max(image_interval_s, length_m / max_speed_mps) + hold_s; }
  /// Take-off → out → views → back → landing, for legs between consecutive views `legs_m`.
  double flight_s(double out_m, const std::vector<double>& legs_m, double back_m) const;
};

/// Half-open ranges [first, last) of positions in the visit order, one per flight.
using FlightRanges = std::vector<std::pair<std::size_t, std::size_t>>;

/// Greedy split of `num_views` views (in visit order): each flight takes views while the flight
/// (out from home, the legs, back home) fits into `budget_s`. `leg_m[i]` is the leg from view i
/// to view i+1; out_m(i) / back_m(i) the transit from home to view i / from view i home.
/// Throws InputError naming the view (`describe_view(i)`, e.g. "view 17 at (x, y, z)") if a single
/// view does not fit.
FlightRanges split_into_flights(std::size_t num_views, const std::vector<double>& leg_m,
                                const std::function<double(std::size_t)>& out_m,
                                const std::function<double(std::size_t)>& back_m, const FlightTimeModel& model,
                                double budget_s, const std::function<std::string(std::size_t)>& describe_view = {});

}  // namespace reconplan
