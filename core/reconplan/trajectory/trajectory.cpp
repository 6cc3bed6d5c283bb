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
#include "reconplan/util/progress.h"
#include "reconplan/util/termination.h"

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
  /// With vertical_takeoff: straight up above home to the transit height, level to above the view,
  /// straight down to it (climb_cruise_descend); the router only when no transit height works.
  const std::vector<Vec3d>& transit(std::size_t i) {
    auto it = transit_.find(i);
    if (it != transit_.end()) return it->second;
    const Vec3d& view = views_[tour_.order[i]].position;
    std::optional<std::vector<Vec3d>> leg;
    if (options_.vertical_takeoff) leg = climb_cruise_descend(view);
    if (!leg) {
      const std::vector<Vec3d> straight{home_, view};
      leg = polyline_safe(airspace_, straight)
                ? straight
                : route(home_, view, fmt::format("the transit from home to view {}", tour_.order[i]));
    }
    return transit_.emplace(i, std::move(*leg)).first->second;
  }

  /// transit(i) when it needs no routing (it is then kept), else the climb-and-fly line at the
  /// view's height (a lower bound): the flight split probes every view as a possible last one,
  /// and routing all of them would dominate the stage.
  std::vector<Vec3d> transit_estimate(std::size_t i) {
    auto it = transit_.find(i);
    if (it != transit_.end()) return it->second;
    const Vec3d& view = views_[tour_.order[i]].position;
    if (options_.vertical_takeoff) {
      if (auto leg = climb_cruise_descend(view)) return transit_.emplace(i, std::move(*leg)).first->second;
    }
    if (options_.vertical_takeoff && view.z() > home_.z() + kCoincident) {
      return {home_, Vec3d(home_.x(), home_.y(), view.z()), view};
    }
    return {home_, view};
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

  // Home → above home → above the view → the view, at the lowest transit height (from the higher of
  // home and view, in steps of the route resolution up to the airspace's top) where every piece is
  // safe. The height only rises and then falls: no dive on the way.
  std::optional<std::vector<Vec3d>> climb_cruise_descend(const Vec3d& view) const {
    const double lowest = std::max(home_.z(), view.z());
    const double top = airspace_ != nullptr ? airspace_->bounds().max().z() : lowest;
    for (double z = lowest; z <= top + 1e-9; z += options_.route_resolution_m) {
      std::vector<Vec3d> leg{home_};
      for (const Vec3d& p : {Vec3d(home_.x(), home_.y(), z), Vec3d(view.x(), view.y(), z), view}) {
        if ((p - leg.back()).norm() >= kCoincident) leg.push_back(p);
      }
      if (leg.size() == 1) leg.push_back(view);
      if (polyline_safe(airspace_, leg)) return leg;
      if (airspace_ == nullptr) break;
    }
    return std::nullopt;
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
  /// `fixed[l]`: leg l is flown along its polyline by design (the transits), never splined.
  FlightBuilder(std::vector<KeyNode> keys, std::vector<std::vector<Vec3d>> legs, std::vector<bool> fixed,
                const Airspace* airspace, const TrajectoryOptions& options, const Gimbal& gimbal)
      : keys_(std::move(keys)), legs_(std::move(legs)), airspace_(airspace), options_(options), gimbal_(gimbal),
        fixed_(std::move(fixed)), polyline_mode_(fixed_) {}

  void build() {
    std::vector<char> ever_rerouted(legs_.size(), 0);
    for (int iteration = 0;; ++iteration) {
      // A safe point of Ctrl-C: a fit and its safety check over thousands of legs take seconds.
      Termination::throw_if_cancelled("during the trajectory stage");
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
    for (std::size_t l = 0; l < legs_.size(); ++l) polyline_legs_ += polyline_mode_[l] && !fixed_[l] ? 1 : 0;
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
      all[i].pitch_deg = gimbal_.clamp_pitch(all[i].pitch_deg);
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
    // Heading and pitch turn at a steady rate along the leg, from a's to b's (the spline's extra
    // coordinates can overshoot, e.g. the pitch past the gimbal's stop).
    double length = 0.0;
    for (std::size_t i = 1; i < out.size(); ++i) length += (out[i].position - out[i - 1].position).norm();
    double along = 0.0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (i > 0) along += (out[i].position - out[i - 1].position).norm();
      const double t = length > 0.0 ? along / length : 1.0;
      out[i].yaw_deg = (1 - t) * a.yaw_deg + t * b.yaw_deg;
      out[i].pitch_deg = (1 - t) * a.pitch_deg + t * b.pitch_deg;
    }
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
  Gimbal gimbal_;
  std::vector<bool> fixed_;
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

// The turn (deg) of the shortest heading change from yaw a to yaw b.
double turn_deg(double a, double b) { return std::abs(std::remainder(b - a, 360.0)); }

// The heading turn and gimbal tilt (deg) from one view's orientation to the next's; for the first
// view of a flight (no previous) the heading and gimbal at take-off are not known: a half turn and
// the full tilt.
std::pair<double, double> orientation_change(const Gimbal& gimbal, const ViewPose* previous, const ViewPose& view) {
  if (previous == nullptr) return {180.0, gimbal.max_pitch_deg - gimbal.min_pitch_deg};
  return {turn_deg(previous->yaw_deg, view.yaw_deg),
          std::abs(gimbal.clamp_pitch(view.pitch_deg) - gimbal.clamp_pitch(previous->pitch_deg))};
}

// The hold at a view (flights.h ViewHold): all of the orientation change may be left on arrival.
ViewHold hold_after(const FlightTimeModel& model, const ViewPose* previous, const ViewPose& view) {
  const auto [turn, tilt] = orientation_change(model.gimbal, previous, view);
  return model.view_hold(turn, tilt);
}

// Flying a polyline while heading and pitch change by turn/tilt, spread along its length.
double polyline_s(const FlightTimeModel& model, const std::vector<Vec3d>& polyline, double turn = 0.0, double tilt = 0.0) {
  const double length = polyline_length(polyline);
  double t = 0.0;
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    const double share = length > 0.0 ? (polyline[i] - polyline[i - 1]).norm() / length : 1.0;
    t += model.segment_s(polyline[i - 1], polyline[i], share * turn, share * tilt);
  }
  return length > 0.0 ? t : model.segment_s(Vec3d::Zero(), Vec3d::Zero(), turn, tilt);
}

// Flying the samples [first, last].
double samples_s(const FlightTimeModel& model, const std::vector<PathSample>& samples, std::size_t first, std::size_t last) {
  double t = 0.0;
  for (std::size_t i = first + 1; i <= last; ++i) {
    t += model.segment_s(samples[i - 1].position, samples[i].position, turn_deg(samples[i - 1].yaw_deg, samples[i].yaw_deg),
                         samples[i].pitch_deg - samples[i - 1].pitch_deg);
  }
  return t;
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
    return KeyNode{v.position, yaw, model.gimbal.clamp_pitch(v.pitch_deg), static_cast<std::int64_t>(tour.order[position])};
  };
  keys.push_back({home, yaw, model.gimbal.clamp_pitch(views[tour.order[first]].pitch_deg), -1});
  legs.push_back(provider.transit(first));
  for (std::size_t p = first; p < last; ++p) {
    keys.push_back(key_for(p));
    if (p + 1 < last) legs.push_back(provider.between(p));
  }
  auto back = provider.transit(last - 1);
  std::reverse(back.begin(), back.end());
  legs.push_back(std::move(back));
  keys.push_back({home, keys.back().yaw_deg, keys.back().pitch_deg, -1});
  std::vector<bool> fixed(legs.size(), false);
  fixed.front() = fixed.back() = true;  // transits: climb, cruise, descend as planned

  FlightBuilder builder(keys, legs, fixed, airspace, options, model.gimbal);
  builder.build();
  Flight flight;
  std::vector<std::vector<std::size_t>> ranges;
  flight.samples = builder.samples(&ranges);
  for (std::size_t p = first; p < last; ++p) flight.views.push_back(tour.order[p]);
  flight.images = flight.views.size();
  flight.distance_m = flight.samples.back().distance_m;
  flight.spline_rerouted_legs = builder.spline_rerouted();
  flight.polyline_legs = builder.polyline_legs();

  // The stop at every view (key nodes 1 .. n).
  std::vector<ViewHold> holds;
  for (std::size_t p = first; p < last; ++p) {
    holds.push_back(hold_after(model, p == first ? nullptr : &views[tour.order[p - 1]], views[tour.order[p]]));
  }
  if (model.kind == TimeModel::T1) {
    std::vector<double> leg_lengths;
    for (const auto& r : ranges) leg_lengths.push_back(flight.samples[r[1]].distance_m - flight.samples[r[0]].distance_m);
    const std::vector<double> between(leg_lengths.begin() + 1, leg_lengths.end() - 1);
    flight.duration_s = model.t1_flight_s(leg_lengths.front(), between, leg_lengths.back());
  } else {
    flight.duration_s = samples_s(model, flight.samples, 0, flight.samples.size() - 1);
    for (const ViewHold& h : holds) flight.duration_s += h.hold_s;
  }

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
        w.pitch_deg = k.pitch_deg;
        w.hold_s = holds[key - 1].hold_s;
        w.turn_s = holds[key - 1].turn_s;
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

std::size_t conform_to_flight_options(Trajectory& trajectory, const FlightOptions& options) {
  const FlightTimeModel model = FlightTimeModel::from(options);
  const ViewHold worst = hold_after(model, nullptr, ViewPose{});
  std::size_t clamped = 0;
  auto clamp = [&](double& pitch) {
    const double inside = model.gimbal.clamp_pitch(pitch);
    clamped += inside != pitch ? 1 : 0;
    pitch = inside;
  };
  for (Flight& flight : trajectory.flights) {
    for (PathSample& s : flight.samples) clamp(s.pitch_deg);
    for (Waypoint& w : flight.waypoints) {
      clamp(w.pitch_deg);
      if (w.kind == WaypointKind::View && !(w.hold_s > 0.0)) {
        w.hold_s = worst.hold_s;
        w.turn_s = worst.turn_s;
      }
    }
  }
  return clamped;
}

Trajectory plan_trajectory(const std::vector<ViewPose>& views, const TourResult& tour, const Airspace* airspace,
                           const Vec3d& home, const TrajectoryOptions& trajectory_options,
                           const FlightOptions& flight_options) {
  trajectory_options.check();
  flight_options.check();
  validate(views, tour, airspace, home);
  const FlightTimeModel model = FlightTimeModel::from(flight_options);
  // The vehicle stands on the ground below home (the lowest safe point): rising to home and
  // landing from it count too.
  double home_ground_z = airspace != nullptr ? airspace->ground_height(home.head<2>()) : home.z();
  if (!std::isfinite(home_ground_z) || home_ground_z > home.z()) home_ground_z = home.z();
  const Vec3d ground(home.x(), home.y(), home_ground_z);
  const double ground_s = model.kind == TimeModel::T1 ? 0.0 : model.segment_s(ground, home) + model.segment_s(home, ground);
  LegProvider provider(views, tour, airspace, home, trajectory_options);
  const std::size_t n = views.size();

  // Times for the split: photo to photo along the (safe, unsmoothed) legs, take-off to the first
  // photo, last photo to landing (transits estimated, see LegProvider::transit_estimate).
  auto view_at = [&](std::size_t i) -> const ViewPose& { return views[tour.order[i]]; };
  const bool t1 = model.kind == TimeModel::T1;
  std::vector<double> leg_s(n > 0 ? n - 1 : 0);
  Progress leg_progress("trajectory: legs between views", leg_s.size());
  for (std::size_t i = 0; i + 1 < n; ++i) {
    leg_progress.update(i);
    Termination::throw_if_cancelled("while routing the legs of the trajectory");
    const auto& leg = provider.between(i);
    const auto [turn, tilt] = orientation_change(model.gimbal, &view_at(i), view_at(i + 1));
    leg_s[i] = t1 ? model.t1_photo_leg_s(polyline_length(leg))
                  : polyline_s(model, leg, turn, tilt) + model.view_hold(turn, tilt).hold_s;
  }
  leg_progress.finish_if_shown(fmt::format("{} routed around obstacles", provider.routed()));
  auto out_s = [&](std::size_t i) {
    const auto leg = provider.transit_estimate(i);
    if (t1) return model.t1_transit_s(polyline_length(leg)) + model.settle_s;
    return ground_s + polyline_s(model, leg) + hold_after(model, nullptr, view_at(i)).hold_s;
  };
  auto back_s = [&](std::size_t i) {
    auto leg = provider.transit_estimate(i);
    if (t1) return model.t1_transit_s(polyline_length(leg));
    std::reverse(leg.begin(), leg.end());
    return polyline_s(model, leg);
  };
  auto describe = [&](std::size_t i) {
    return fmt::format("view {} at {}", tour.order[i], point_str(views[tour.order[i]].position));
  };

  // Split on these times, then measure the flights on the smooth,
  // routed path; a flight that came out too long triggers a split with a smaller budget.
  double budget = flight_options.max_flight_time_s;
  Trajectory trajectory;
  for (int attempt = 0;; ++attempt) {
    FlightRanges ranges;
    try {
      ranges = split_into_flights(n, leg_s, out_s, back_s, budget, describe);
    } catch (const InputError& e) {
      if (attempt == 0) throw;
      // The budget was lowered below the battery because smoothed flights came out longer.
      throw InputError(fmt::format("{} (the split keeps {:.0f} s of the {:.0f} s battery in reserve because the "
                                   "smoothed flights came out longer than their legs)",
                                   e.what(), flight_options.max_flight_time_s - budget, flight_options.max_flight_time_s));
    }
    std::vector<Flight> flights;
    double worst_excess = 0.0;
    Progress flight_progress(attempt == 0 ? "trajectory: smoothing flights"
                                          : fmt::format("trajectory: smoothing flights (split {})", attempt + 1),
                             ranges.size());
    for (const auto& [first, last] : ranges) {
      flight_progress.update(flights.size());
      Termination::throw_if_cancelled("while smoothing the flights of the trajectory");
      flights.push_back(make_flight(provider, views, tour, first, last, home, airspace, trajectory_options, model));
      flights.back().duration_s += ground_s;
      worst_excess = std::max(worst_excess, flights.back().duration_s - flight_options.max_flight_time_s);
    }
    flight_progress.finish_if_shown(worst_excess <= 0.0 ? std::string("every flight within the battery")
                                               : fmt::format("a flight {:.0f} s too long: splitting again", worst_excess));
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
  trajectory.home_ground_z = home_ground_z;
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
  trajectory.details["time_model"] = t1 ? "t1" : "vehicle";
  trajectory.details["vehicle"] = {{"name", model.vehicle.name},
                                   {"horizontal_speed_mps", model.vehicle.horizontal_speed_mps},
                                   {"climb_speed_mps", model.vehicle.climb_speed_mps},
                                   {"descent_speed_mps", model.vehicle.descent_speed_mps},
                                   {"yaw_rate_deg_s", model.vehicle.yaw_rate_deg_s}};
  trajectory.details["gimbal"] = {{"min_pitch_deg", model.gimbal.min_pitch_deg},
                                  {"max_pitch_deg", model.gimbal.max_pitch_deg},
                                  {"rate_deg_s", model.gimbal.rate_deg_s}};
  spdlog::info("trajectory: {} flights, {} images, {:.0f} m, {:.1f} min estimated; {} legs routed around obstacles, "
               "{} splines rerouted with via-points, {} legs flown as polylines",
               trajectory.flights.size(), trajectory.images, trajectory.distance_m, trajectory.duration_s / 60.0,
               provider.routed(), spline_rerouted, polyline);
  return trajectory;
}

}  // namespace reconplan
