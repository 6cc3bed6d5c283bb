#include "reconplan/trajectory/trajectory.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include "reconplan/airspace/vertical_room.h"
#include "reconplan/tour/tour_legs.h"
#include "reconplan/trajectory/bspline.h"
#include "reconplan/trajectory/flights.h"
#include "reconplan/trajectory/leg_router.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

constexpr double kCoincident = 1e-3;  // data points closer than this are merged

std::string point_str(const Vec3d& p) { return fmt::format("({:.2f}, {:.2f}, {:.2f})", p.x(), p.y(), p.z()); }

double unwrap_near(double yaw, double reference) {
  return reference + std::remainder(yaw - reference, 360.0);
}

bool polyline_safe(const Airspace* airspace, const std::vector<Vec3d>& polyline) {
  if (airspace == nullptr) return true;
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    if (!airspace->is_segment_safe(polyline[i - 1], polyline[i])) return false;
  }
  return true;
}

std::vector<Vec3d> densify(const std::vector<Vec3d>& polyline) {
  std::vector<Vec3d> out{polyline.front()};
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    out.push_back(0.5 * (polyline[i - 1] + polyline[i]));
    out.push_back(polyline[i]);
  }
  return out;
}

// One key node of a flight: home or a view, with the orientation the path carries there.
struct KeyNode {
  Vec3d position;
  double yaw_deg;    // unwrapped along the flight
  double pitch_deg;
  std::int64_t view;  // -1 for home
};

// Everything that is computed once for all flight splits: safe legs between consecutive views
// and transits between home and any view.
class LegProvider {
 public:
  LegProvider(const std::vector<ViewPose>& views, const TourResult& tour, const Airspace* airspace, const Vec3d& home,
              const TrajectoryOptions& options)
      : views_(views), tour_(tour), airspace_(airspace), home_(home), options_(options) {
    if (airspace_ != nullptr) router_.emplace(*airspace_, options.route_resolution_m);
  }

  /// The safe polyline from tour position i to i + 1.
  const std::vector<Vec3d>& between(std::size_t i) {
    auto it = between_.find(i);
    if (it != between_.end()) return it->second;
    const Vec3d& a = views_[tour_.order[i]].position;
    const Vec3d& b = views_[tour_.order[i + 1]].position;
    std::vector<Vec3d> leg = tour_.legs[i + 1];
    if (leg.size() < 2 || (leg.front() - a).norm() > kCoincident || (leg.back() - b).norm() > kCoincident) {
      throw InputError(fmt::format("trajectory: tour leg {} does not connect views {} and {}", i + 1,
                                   tour_.order[i], tour_.order[i + 1]));
    }
    leg.front() = a;
    leg.back() = b;
    if (!polyline_safe(airspace_, leg)) leg = route(a, b, fmt::format("the leg between views {} and {}", tour_.order[i], tour_.order[i + 1]));
    return between_.emplace(i, std::move(leg)).first->second;
  }

  /// The safe polyline from home to the view at tour position i (reverse it for the way back).
  const std::vector<Vec3d>& transit(std::size_t i) {
    auto it = transit_.find(i);
    if (it != transit_.end()) return it->second;
    const Vec3d& view = views_[tour_.order[i]].position;
    std::vector<Vec3d> leg{home_};
    Vec3d from = home_;
    if (options_.vertical_takeoff && view.z() > home_.z() + kCoincident) {
      const Vec3d above(home_.x(), home_.y(), view.z());
      if (airspace_ == nullptr || airspace_->is_segment_safe(home_, above)) {
        leg.push_back(above);
        from = above;
      }
    }
    std::vector<Vec3d> rest{from, view};
    if (!polyline_safe(airspace_, rest)) rest = route(from, view, fmt::format("the transit from home to view {}", tour_.order[i]));
    leg.insert(leg.end(), rest.begin() + 1, rest.end());
    if ((leg[leg.size() - 1] - leg[leg.size() - 2]).norm() < kCoincident) leg.erase(leg.end() - 2);
    return transit_.emplace(i, std::move(leg)).first->second;
  }

  /// Length of transit(i) if it was computed, else of the straight climb-and-fly line (exact when
  /// that is safe, a lower bound otherwise): the flight split probes every view as a possible
  /// last one, and routing all of them would dominate the stage.
  double transit_estimate(std::size_t i) const {
    auto it = transit_.find(i);
    if (it != transit_.end()) return polyline_length(it->second);
    const Vec3d& view = views_[tour_.order[i]].position;
    if (options_.vertical_takeoff && view.z() > home_.z()) {
      const Vec3d above(home_.x(), home_.y(), view.z());
      return (above - home_).norm() + (view - above).norm();
    }
    return (view - home_).norm();
  }

  std::size_t routed() const { return routed_; }

 private:
  std::vector<Vec3d> route(const Vec3d& a, const Vec3d& b, const std::string& what) {
    auto path = router_->route(a, b);
    if (!path) {
      throw InputError(fmt::format("trajectory: {} ({} → {}) has no collision-free route through the airspace at "
                                   "{} m resolution; the view is unreachable (lower trajectory.route_resolution_m "
                                   "or move the view). At the start {}; at the end {}",
                                   what, point_str(a), point_str(b), options_.route_resolution_m,
                                   describe_vertical_room(*airspace_, a), describe_vertical_room(*airspace_, b)));
    }
    ++routed_;
    return *path;
  }

  const std::vector<ViewPose>& views_;
  const TourResult& tour_;
  const Airspace* airspace_;
  Vec3d home_;
  const TrajectoryOptions& options_;
  std::optional<LegRouter> router_;
  std::map<std::size_t, std::vector<Vec3d>> between_, transit_;
  std::size_t routed_ = 0;
};

// A flight's path as legs between key nodes, interpolated and checked.
class FlightBuilder {
 public:
  FlightBuilder(std::vector<KeyNode> keys, std::vector<std::vector<Vec3d>> legs, const Airspace* airspace,
                const TrajectoryOptions& options)
      : keys_(std::move(keys)), legs_(std::move(legs)), airspace_(airspace), options_(options),
        polyline_mode_(legs_.size(), false) {}

  void build() {
    std::vector<char> ever_rerouted(legs_.size(), 0);
    for (int iteration = 0;; ++iteration) {
      fit();
      const std::vector<char> safe = legs_safe();
      std::vector<std::size_t> unsafe;
      for (std::size_t l = 0; l < legs_.size(); ++l) {
        if (!polyline_mode_[l] && !safe[l]) unsafe.push_back(l);
      }
      if (unsafe.empty()) break;
      if (iteration < options_.max_reroute_iterations) {
        for (std::size_t l : unsafe) {
          legs_[l] = densify(legs_[l]);
          ever_rerouted[l] = 1;
        }
        continue;
      }
      if (!options_.polyline_fallback) {
        throw Error(fmt::format("trajectory: the spline of leg {} ({} → {}) still leaves the airspace after {} "
                                "rounds of via-points; enable trajectory.polyline_fallback or raise "
                                "max_reroute_iterations",
                                unsafe.front(), point_str(keys_[unsafe.front()].position),
                                point_str(keys_[unsafe.front() + 1].position), options_.max_reroute_iterations));
      }
      for (std::size_t l : unsafe) polyline_mode_[l] = true;
      // The spline is unchanged: the other legs stay as checked.
      break;
    }
    for (char c : ever_rerouted) spline_rerouted_ += c;
    for (bool b : polyline_mode_) polyline_legs_ += b ? 1 : 0;
  }

  /// Samples of the whole flight with distances; throws if anything is unsafe (never expected).
  std::vector<PathSample> samples(std::vector<std::vector<std::size_t>>* leg_sample_ranges) const {
    std::vector<std::vector<PathSample>> legs(legs_.size());
    std::vector<char> safe(legs_.size());
    tbb::parallel_for(std::size_t{0}, legs_.size(), [&](std::size_t l) {
      legs[l] = sample_leg(l);
      safe[l] = samples_safe(legs[l]) ? 1 : 0;
    });
    std::vector<PathSample> all;
    for (std::size_t l = 0; l < legs_.size(); ++l) {
      auto& leg = legs[l];
      if (!safe[l]) {
        throw Error(fmt::format("trajectory: leg {} ({} → {}) could not be made safe; this is a bug, please report it",
                                l, point_str(keys_[l].position), point_str(keys_[l + 1].position)));
      }
      if (!all.empty()) leg.erase(leg.begin());  // shared key node
      if (leg_sample_ranges) leg_sample_ranges->push_back({all.empty() ? 0 : all.size() - 1, all.size() + leg.size() - 1});
      all.insert(all.end(), leg.begin(), leg.end());
    }
    double distance = 0.0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (i > 0) distance += (all[i].position - all[i - 1].position).norm();
      all[i].distance_m = distance;
      all[i].yaw_deg = wrap_yaw_deg(all[i].yaw_deg);
      all[i].pitch_deg = std::clamp(all[i].pitch_deg, -90.0, 90.0);
    }
    return all;
  }

  const std::vector<KeyNode>& keys() const { return keys_; }
  std::size_t spline_rerouted() const { return spline_rerouted_; }
  std::size_t polyline_legs() const { return polyline_legs_; }

 private:
  // Data rows [x, y, z, yaw, pitch]; key_data_[k] is the row of key node k.
  void fit() {
    std::vector<Eigen::Matrix<double, 5, 1>> rows;
    key_data_.assign(keys_.size(), 0);
    auto push = [&](const Vec3d& p, double yaw, double pitch) {
      if (!rows.empty() && (rows.back().head<3>() - p).norm() < kCoincident) return;
      Eigen::Matrix<double, 5, 1> r;
      r << p, yaw, pitch;
      rows.push_back(r);
    };
    push(keys_[0].position, keys_[0].yaw_deg, keys_[0].pitch_deg);
    for (std::size_t l = 0; l < legs_.size(); ++l) {
      const auto& leg = legs_[l];
      const KeyNode &a = keys_[l], &b = keys_[l + 1];
      const double length = polyline_length(leg);
      double along = 0.0;
      for (std::size_t i = 1; i + 1 < leg.size(); ++i) {
        along += (leg[i] - leg[i - 1]).norm();
        const double t = length > 0.0 ? along / length : 0.5;
        push(leg[i], (1 - t) * a.yaw_deg + t * b.yaw_deg, (1 - t) * a.pitch_deg + t * b.pitch_deg);
      }
      // Coincident key nodes (two views at one position) share a row.
      if ((rows.back().head<3>() - b.position).norm() < kCoincident) {
        key_data_[l + 1] = rows.size() - 1;
      } else {
        push(b.position, b.yaw_deg, b.pitch_deg);
        key_data_[l + 1] = rows.size() - 1;
      }
    }
    data_.resize(static_cast<Eigen::Index>(rows.size()), 5);
    for (std::size_t i = 0; i < rows.size(); ++i) data_.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
    if (rows.size() >= 2) {
      spline_ = interpolate_bspline(data_, 3, 3);
    }
  }

  PathSample make_sample(const Eigen::VectorXd& v) const {
    PathSample s;
    s.position = v.head<3>();
    s.yaw_deg = v[3];
    s.pitch_deg = v[4];
    return s;
  }

  std::vector<PathSample> sample_leg(std::size_t l) const {
    std::vector<PathSample> out;
    const KeyNode &a = keys_[l], &b = keys_[l + 1];
    const std::size_t first = key_data_[l], last = key_data_[l + 1];
    if (first == last) {  // coincident key nodes: a single point
      PathSample s;
      s.position = a.position;
      s.yaw_deg = b.yaw_deg;
      s.pitch_deg = b.pitch_deg;
      out.push_back(s);
      out.push_back(s);
    } else if (polyline_mode_[l]) {
      const auto& leg = legs_[l];
      const double length = polyline_length(leg);
      double along = 0.0;
      for (std::size_t i = 1; i < leg.size(); ++i) {
        const double seg = (leg[i] - leg[i - 1]).norm();
        const int m = std::max(1, static_cast<int>(std::ceil(seg / options_.sample_spacing_m)));
        for (int j = (i == 1 ? 0 : 1); j <= m; ++j) {
          const double f = double(j) / m;
          const double t = length > 0.0 ? (along + f * seg) / length : 1.0;
          PathSample s;
          s.position = (1 - f) * leg[i - 1] + f * leg[i];
          s.yaw_deg = (1 - t) * a.yaw_deg + t * b.yaw_deg;
          s.pitch_deg = (1 - t) * a.pitch_deg + t * b.pitch_deg;
          out.push_back(s);
        }
        along += seg;
      }
    } else {
      const auto& u = spline_.parameters;
      for (std::size_t k = first; k < last; ++k) {
        const double chord = (data_.row(static_cast<Eigen::Index>(k + 1)).head<3>() -
                              data_.row(static_cast<Eigen::Index>(k)).head<3>()).norm();
        // Start from the chord; where the arc is longer than the chord, refine until no gap exceeds
        // the spacing.
        int m = std::max(1, static_cast<int>(std::ceil(chord / options_.sample_spacing_m)));
        std::vector<PathSample> interval;
        for (int attempt = 0; attempt < 8; ++attempt) {
          interval.clear();
          for (int j = 0; j <= m; ++j) interval.push_back(make_sample(spline_.curve.evaluate(u[k] + (u[k + 1] - u[k]) * j / m)));
          double widest = 0.0;
          for (std::size_t i = 1; i < interval.size(); ++i) {
            widest = std::max(widest, (interval[i].position - interval[i - 1].position).norm());
          }
          if (widest <= options_.sample_spacing_m) break;
          m = static_cast<int>(std::ceil(m * widest / options_.sample_spacing_m * 1.05)) + 1;
        }
        interval.pop_back();  // the next interval's first sample
        out.insert(out.end(), interval.begin(), interval.end());
      }
      out.push_back(make_sample(spline_.curve.evaluate(u[last])));
    }
    // The key nodes exactly (the spline meets them up to rounding).
    out.front().position = a.position;
    out.back().position = b.position;
    out.front().view = a.view;
    out.back().view = b.view;
    return out;
  }

  /// Per leg: its samples are safe (checked in parallel: the airspace queries are most of a
  /// trajectory's time, and the legs are independent).
  std::vector<char> legs_safe() const {
    std::vector<char> safe(legs_.size(), 1);
    tbb::parallel_for(std::size_t{0}, legs_.size(), [&](std::size_t l) {
      if (!polyline_mode_[l]) safe[l] = samples_safe(sample_leg(l)) ? 1 : 0;
    });
    return safe;
  }

  bool samples_safe(const std::vector<PathSample>& samples) const {
    if (airspace_ == nullptr) return true;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (!airspace_->is_safe(samples[i].position)) return false;
      if (i > 0 && !airspace_->is_segment_safe(samples[i - 1].position, samples[i].position)) return false;
    }
    return true;
  }

  std::vector<KeyNode> keys_;
  std::vector<std::vector<Vec3d>> legs_;
  const Airspace* airspace_;
  const TrajectoryOptions& options_;
  std::vector<bool> polyline_mode_;
  Eigen::MatrixXd data_;
  std::vector<std::size_t> key_data_;
  SplineInterpolation spline_;
  std::size_t spline_rerouted_ = 0, polyline_legs_ = 0;
};

// Douglas-Peucker on samples[first..last] that also splits any segment that is not safe.
void simplify(const std::vector<PathSample>& samples, std::size_t first, std::size_t last, double tolerance,
              const Airspace* airspace, std::vector<std::size_t>& keep) {
  if (last <= first + 1) return;
  const Vec3d a = samples[first].position, b = samples[last].position;
  const Vec3d ab = b - a;
  const double len2 = ab.squaredNorm();
  double worst = -1.0;
  std::size_t worst_index = first + 1;
  for (std::size_t i = first + 1; i < last; ++i) {
    const Vec3d ap = samples[i].position - a;
    const double t = len2 > 0.0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (ap - t * ab).norm();
    if (d > worst) {
      worst = d;
      worst_index = i;
    }
  }
  if (worst <= tolerance && (airspace == nullptr || airspace->is_segment_safe(a, b))) return;
  simplify(samples, first, worst_index, tolerance, airspace, keep);
  keep.push_back(worst_index);
  simplify(samples, worst_index, last, tolerance, airspace, keep);
}

Flight make_flight(LegProvider& provider, const std::vector<ViewPose>& views, const TourResult& tour,
                   std::size_t first, std::size_t last, const Vec3d& home, const Airspace* airspace,
                   const TrajectoryOptions& options, const FlightTimeModel& model) {
  std::vector<KeyNode> keys;
  std::vector<std::vector<Vec3d>> legs;
  double yaw = views[tour.order[first]].yaw_deg;
  auto key_for = [&](std::size_t position) {
    const ViewPose& v = views[tour.order[position]];
    yaw = unwrap_near(v.yaw_deg, yaw);
    return KeyNode{v.position, yaw, v.pitch_deg, static_cast<std::int64_t>(tour.order[position])};
  };
  keys.push_back({home, yaw, views[tour.order[first]].pitch_deg, -1});
  legs.push_back(provider.transit(first));
  for (std::size_t p = first; p < last; ++p) {
    keys.push_back(key_for(p));
    if (p + 1 < last) legs.push_back(provider.between(p));
  }
  auto back = provider.transit(last - 1);
  std::reverse(back.begin(), back.end());
  legs.push_back(std::move(back));
  keys.push_back({home, keys.back().yaw_deg, keys.back().pitch_deg, -1});

  FlightBuilder builder(keys, legs, airspace, options);
  builder.build();
  Flight flight;
  std::vector<std::vector<std::size_t>> ranges;
  flight.samples = builder.samples(&ranges);
  for (std::size_t p = first; p < last; ++p) flight.views.push_back(tour.order[p]);
  flight.images = flight.views.size();
  flight.distance_m = flight.samples.back().distance_m;
  flight.spline_rerouted_legs = builder.spline_rerouted();
  flight.polyline_legs = builder.polyline_legs();

  // Leg lengths along the path for the time estimate.
  std::vector<double> leg_lengths;
  for (const auto& r : ranges) leg_lengths.push_back(flight.samples[r[1]].distance_m - flight.samples[r[0]].distance_m);
  const double out = leg_lengths.front(), back_m = leg_lengths.back();
  std::vector<double> between(leg_lengths.begin() + 1, leg_lengths.end() - 1);
  flight.duration_s = model.flight_s(out, between, back_m);

  // Waypoints: home, then per leg the simplified path and the view at its end.
  std::vector<std::size_t> keep{0};
  for (const auto& r : ranges) {
    simplify(flight.samples, r[0], r[1], options.waypoint_tolerance_m, airspace, keep);
    keep.push_back(r[1]);
  }
  std::size_t key = 0;
  for (std::size_t index : keep) {
    const PathSample& s = flight.samples[index];
    Waypoint w;
    w.position = s.position;
    w.yaw_deg = s.yaw_deg;
    w.pitch_deg = s.pitch_deg;
    const bool is_key = key < ranges.size() + 1 && index == (key == 0 ? 0 : ranges[key - 1][1]);
    if (is_key) {
      const KeyNode& k = builder.keys()[key];
      w.kind = k.view < 0 ? WaypointKind::Home : WaypointKind::View;
      w.view = k.view;
      if (k.view >= 0) {
        w.yaw_deg = wrap_yaw_deg(views[static_cast<std::size_t>(k.view)].yaw_deg);
        w.pitch_deg = views[static_cast<std::size_t>(k.view)].pitch_deg;
      }
      ++key;
    }
    flight.waypoints.push_back(w);
  }
  return flight;
}

void validate(const std::vector<ViewPose>& views, const TourResult& tour, const Airspace* airspace, const Vec3d& home) {
  if (views.empty()) throw InputError("trajectory: no views to fly to (the plan has no views)");
  if (tour.order.size() != views.size()) {
    throw InputError(fmt::format("trajectory: the tour visits {} views but there are {}", tour.order.size(), views.size()));
  }
  std::vector<char> seen(views.size(), 0);
  for (auto i : tour.order) {
    if (i >= views.size() || seen[i]) throw InputError("trajectory: the tour order is not a permutation of the views");
    seen[i] = 1;
  }
  if (tour.legs.size() != views.size() + 1) {
    throw InputError(fmt::format("trajectory: the tour has {} legs, expected {}", tour.legs.size(), views.size() + 1));
  }
  if (!home.allFinite()) throw InputError("trajectory: the home position is not finite");
  if (airspace != nullptr) {
    if (!airspace->is_safe(home)) {
      throw InputError("trajectory: home " + point_str(home) +
                       " is outside the safe airspace (inside a building?); set flights.home or use 'auto'");
    }
    for (std::size_t i = 0; i < views.size(); ++i) {
      if (!airspace->is_safe(views[i].position)) {
        throw InputError(fmt::format("trajectory: view {} at {} is outside the safe airspace", i, point_str(views[i].position)));
      }
    }
  }
}

}  // namespace

Trajectory plan_trajectory(const std::vector<ViewPose>& views, const TourResult& tour, const Airspace* airspace,
                           const Vec3d& home, const TrajectoryOptions& trajectory_options,
                           const FlightOptions& flight_options) {
  trajectory_options.check();
  flight_options.check();
  validate(views, tour, airspace, home);
  const FlightTimeModel model = FlightTimeModel::from(flight_options);
  LegProvider provider(views, tour, airspace, home, trajectory_options);
  const std::size_t n = views.size();

  std::vector<double> leg_m(n > 0 ? n - 1 : 0);
  for (std::size_t i = 0; i + 1 < n; ++i) leg_m[i] = polyline_length(provider.between(i));
  auto out_m = [&](std::size_t i) { return provider.transit_estimate(i); };
  auto describe = [&](std::size_t i) {
    return fmt::format("view {} at {}", tour.order[i], point_str(views[tour.order[i]].position));
  };

  // Split on the polyline lengths (transits estimated), then measure the flights on the smooth,
  // routed path; a flight that came out too long triggers a split with a smaller budget.
  double budget = flight_options.max_flight_time_s;
  Trajectory trajectory;
  for (int attempt = 0;; ++attempt) {
    const FlightRanges ranges = split_into_flights(n, leg_m, out_m, out_m, model, budget, describe);
    std::vector<Flight> flights;
    double worst_excess = 0.0;
    for (const auto& [first, last] : ranges) {
      flights.push_back(make_flight(provider, views, tour, first, last, home, airspace, trajectory_options, model));
      worst_excess = std::max(worst_excess, flights.back().duration_s - flight_options.max_flight_time_s);
    }
    if (worst_excess <= 0.0) {
      trajectory.flights = std::move(flights);
      break;
    }
    if (attempt >= 20) {
      throw Error(fmt::format("flights: could not split the path into flights of at most {:.0f} s (the smoothed "
                              "path stays {:.1f} s too long)",
                              flight_options.max_flight_time_s, worst_excess));
    }
    budget -= worst_excess + 0.5;
  }

  trajectory.home = home;
  trajectory.home_ground_z = airspace != nullptr ? airspace->ground_height(home.head<2>()) : home.z();
  if (!std::isfinite(trajectory.home_ground_z) || trajectory.home_ground_z > home.z()) trajectory.home_ground_z = home.z();
  std::size_t spline_rerouted = 0, polyline = 0;
  for (const Flight& f : trajectory.flights) {
    trajectory.distance_m += f.distance_m;
    trajectory.duration_s += f.duration_s;
    trajectory.images += f.images;
    spline_rerouted += f.spline_rerouted_legs;
    polyline += f.polyline_legs;
  }
  trajectory.details["routed_legs"] = provider.routed();
  trajectory.details["spline_rerouted_legs"] = spline_rerouted;
  trajectory.details["polyline_legs"] = polyline;
  trajectory.details["tour_length_m"] = tour.length_m;
  spdlog::info("trajectory: {} flights, {} images, {:.0f} m, {:.1f} min estimated; {} legs routed around obstacles, "
               "{} splines rerouted with via-points, {} legs flown as polylines",
               trajectory.flights.size(), trajectory.images, trajectory.distance_m, trajectory.duration_s / 60.0,
               provider.routed(), spline_rerouted, polyline);
  return trajectory;
}

}  // namespace reconplan
