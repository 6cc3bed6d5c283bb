#include "reconplan/trajectory/flights.h"

#include <fmt/format.h>

#include "reconplan/util/error.h"

namespace reconplan {

double FlightTimeModel::flight_s(double out_m, const std::vector<double>& legs_m, double back_m) const {
  double t = transit_s(out_m) + hold_s;  // the first image is taken on arrival
  for (double leg : legs_m) t += photo_leg_s(leg);
  return t + transit_s(back_m);
}

FlightRanges split_into_flights(std::size_t num_views, const std::vector<double>& leg_m,
                                const std::function<double(std::size_t)>& out_m,
                                const std::function<double(std::size_t)>& back_m, const FlightTimeModel& model,
                                double budget_s, const std::function<std::string(std::size_t)>& describe_view) {
  FlightRanges ranges;
  std::size_t first = 0;
  while (first < num_views) {
    // Time from take-off until the image at view `last - 1`.
    double until_last = model.transit_s(out_m(first)) + model.hold_s;
    const double single = until_last + model.transit_s(back_m(first));
    if (single > budget_s) {
      throw InputError(fmt::format(
          "flights: {} cannot be reached and returned from within one battery: "
          "it needs {:.0f} s ({:.0f} m out, {:.0f} m back at {} m/s), flights.max_flight_time_s allows {:.0f} s; "
          "raise max_flight_time_s or max_speed_mps, or choose a home closer to the scene",
          describe_view ? describe_view(first) : fmt::format("the view at tour position {}", first), single, out_m(first), back_m(first), model.max_speed_mps, budget_s));
    }
    std::size_t last = first + 1;
    while (last < num_views) {
      const double extended = until_last + model.photo_leg_s(leg_m[last - 1]);
      if (extended + model.transit_s(back_m(last)) > budget_s) break;
      until_last = extended;
      ++last;
    }
    ranges.emplace_back(first, last);
    first = last;
  }
  return ranges;
}

}  // namespace reconplan
