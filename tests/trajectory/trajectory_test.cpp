// The trajectory stage on a scene with a wall between the views (tests/tour/wall_airspace.h).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "reconplan/tour/tour_legs.h"
#include "reconplan/tour/two_opt.h"
#include "reconplan/trajectory/flights.h"
#include "reconplan/trajectory/home.h"
#include "reconplan/trajectory/leg_router.h"
#include "reconplan/trajectory/trajectory.h"
#include "reconplan/util/error.h"
#include "tour/wall_airspace.h"

namespace reconplan {
namespace {

using testing::WallAirspace;

// Views on both sides of the wall, below its top, so straight legs across it are unsafe.
std::vector<ViewPose> views_around_wall() {
  std::vector<ViewPose> views;
  for (double x : {20.0, 35.0, 75.0, 90.0}) {
    for (double y = 15.0; y <= 85.0; y += 14.0) {
      ViewPose v;
      v.position = Vec3d(x, y, 25.0 + 0.1 * y);
      v.yaw_deg = x < 55 ? 90.0 : 270.0;  // looking at the wall
      v.pitch_deg = -30.0 - 0.2 * y;
      views.push_back(v);
    }
  }
  return views;
}

TourResult straight_tour(const std::vector<ViewPose>& views, const Vec3d& home, const Airspace* airspace) {
  TourProblem problem;
  for (const auto& v : views) problem.stops.push_back(v.position);
  problem.home = home;
  problem.airspace = airspace;
  const auto nodes = tour_nodes(problem);
  const auto search = tsp::improve_tour(nodes, tsp::euclidean_cost(nodes), {});
  std::vector<std::uint32_t> order;
  for (std::size_t i = 1; i < search.tour.size(); ++i) order.push_back(search.tour[i] - 1);
  return make_tour_result(problem, order, straight_legs(problem, order));
}

void expect_flight_safe(const Flight& flight, const Airspace& airspace) {
  for (std::size_t i = 0; i < flight.samples.size(); ++i) {
    ASSERT_TRUE(airspace.is_safe(flight.samples[i].position)) << "sample " << i;
    if (i > 0) {
      ASSERT_TRUE(airspace.is_segment_safe(flight.samples[i - 1].position, flight.samples[i].position)) << "sample " << i;
      ASSERT_LE((flight.samples[i].position - flight.samples[i - 1].position).norm(), 0.5 + 1e-9) << "spacing";
    }
  }
  for (std::size_t i = 1; i < flight.waypoints.size(); ++i) {
    ASSERT_TRUE(airspace.is_segment_safe(flight.waypoints[i - 1].position, flight.waypoints[i].position))
        << "waypoint segment " << i;
  }
}

TEST(Trajectory, SplineAroundAWallIsInsideTheAirspace) {
  const auto airspace = WallAirspace::standard();
  const auto views = views_around_wall();
  const Vec3d home(3, 3, 1);
  const TourResult tour = straight_tour(views, home, &airspace);
  ASSERT_GT(tour.details.at("num_unsafe_legs").get<std::size_t>(), 0u) << "the fixture must have legs across the wall";

  const Trajectory t = plan_trajectory(views, tour, &airspace, home, {}, {});
  ASSERT_FALSE(t.flights.empty());
  std::vector<int> seen(views.size(), 0);
  for (const Flight& f : t.flights) {
    expect_flight_safe(f, airspace);
    EXPECT_EQ(f.samples.front().position, home);
    EXPECT_EQ(f.samples.back().position, home);
    EXPECT_EQ(f.waypoints.front().kind, WaypointKind::Home);
    EXPECT_EQ(f.waypoints.back().kind, WaypointKind::Home);
    std::size_t view_waypoints = 0;
    for (const Waypoint& w : f.waypoints) {
      if (w.kind != WaypointKind::View) continue;
      ++view_waypoints;
      const ViewPose& v = views.at(static_cast<std::size_t>(w.view));
      EXPECT_EQ(w.position, v.position);
      EXPECT_DOUBLE_EQ(w.pitch_deg, v.pitch_deg);
      EXPECT_DOUBLE_EQ(w.yaw_deg, v.yaw_deg);
    }
    EXPECT_EQ(view_waypoints, f.views.size());
    for (auto v : f.views) ++seen.at(v);
    EXPECT_LE(f.duration_s, 480.0);
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_EQ(t.images, views.size());
  EXPECT_GT(t.details.at("routed_legs").get<std::size_t>(), 0u);
  // The path samples the views in tour order, with pitch in range and yaw wrapped.
  for (const Flight& f : t.flights) {
    std::size_t next = 0;
    for (const PathSample& s : f.samples) {
      EXPECT_GE(s.yaw_deg, 0.0);
      EXPECT_LT(s.yaw_deg, 360.0);
      EXPECT_GE(s.pitch_deg, -90.0);
      EXPECT_LE(s.pitch_deg, 90.0);
      if (s.view >= 0) {
        ASSERT_LT(next, f.views.size());
        EXPECT_EQ(static_cast<std::uint32_t>(s.view), f.views[next++]);
      }
    }
    EXPECT_EQ(next, f.views.size());
  }
}

TEST(Trajectory, YawIsInterpolatedTheShortWayRound) {
  // Two views at yaw 350 and 10: the path in between turns through north, not through 180.
  std::vector<ViewPose> views(2);
  views[0].position = Vec3d(10, 10, 20);
  views[0].yaw_deg = 350;
  views[1].position = Vec3d(30, 10, 20);
  views[1].yaw_deg = 10;
  const Vec3d home(0, 0, 1);
  const TourResult tour = straight_tour(views, home, nullptr);
  const Trajectory t = plan_trajectory(views, tour, nullptr, home, {}, {});
  ASSERT_EQ(t.flights.size(), 1u);
  bool between = false;
  for (const PathSample& s : t.flights[0].samples) {
    if (s.view >= 0) between = !between;
    if (between && s.view < 0) {
      EXPECT_TRUE(s.yaw_deg > 340.0 || s.yaw_deg < 20.0) << s.yaw_deg;
    }
  }
}

// The flight time recomputed here from the samples and holds, by the model's rules (flights.h)
// written out again: each straight piece at the slowest of horizontal, vertical, yaw and gimbal
// speed; the views' holds on top.
double recomputed_duration_s(const Flight& f, const FlightOptions& o) {
  double t = 0.0;
  for (std::size_t i = 1; i < f.samples.size(); ++i) {
    const Vec3d d = f.samples[i].position - f.samples[i - 1].position;
    const double turn = std::abs(std::remainder(f.samples[i].yaw_deg - f.samples[i - 1].yaw_deg, 360.0));
    const double tilt = std::abs(f.samples[i].pitch_deg - f.samples[i - 1].pitch_deg);
    t += std::max({d.head<2>().norm() / o.vehicle.horizontal_speed_mps,
                   d.z() > 0 ? d.z() / o.vehicle.climb_speed_mps : -d.z() / o.vehicle.descent_speed_mps,
                   turn / o.vehicle.yaw_rate_deg_s, tilt / o.gimbal.rate_deg_s});
  }
  for (const Waypoint& w : f.waypoints) t += w.kind == WaypointKind::View ? w.hold_s : 0.0;
  // From the ground up to home and back down (the wall fixture's ground is z = 0).
  const double gap = f.samples.front().position.z();
  return t + gap / o.vehicle.climb_speed_mps + gap / o.vehicle.descent_speed_mps;
}

TEST(Trajectory, FlightSplitRespectsEveryLimit) {
  const auto airspace = WallAirspace::standard();
  const auto views = views_around_wall();
  const Vec3d home(3, 3, 1);
  const TourResult tour = straight_tour(views, home, &airspace);
  FlightOptions options;
  options.max_flight_time_s = 200.0;
  options.image_interval_s = 3.0;
  options.vehicle.horizontal_speed_mps = 4.0;
  options.vehicle.climb_speed_mps = 3.0;
  options.vehicle.descent_speed_mps = 1.5;  // slow descents: over the wall and back cost a lot
  options.waypoint_hold_s = 1.0;
  const Trajectory t = plan_trajectory(views, tour, &airspace, home, {}, options);
  ASSERT_GE(t.flights.size(), 2u);
  double total = 0.0;
  for (const Flight& f : t.flights) {
    EXPECT_LE(f.duration_s, options.max_flight_time_s);
    EXPECT_NEAR(f.duration_s, recomputed_duration_s(f, options), 1e-6);
    // Each hold covers the settle time, the turn and tilt from the previous view (a half turn and
    // the full tilt for the first), the command margin and the image interval, in whole seconds.
    const ViewPose* previous = nullptr;
    for (const Waypoint& w : f.waypoints) {
      if (w.kind != WaypointKind::View) continue;
      const ViewPose& view = views.at(static_cast<std::size_t>(w.view));
      const double turn = previous ? std::abs(std::remainder(view.yaw_deg - previous->yaw_deg, 360.0)) : 180.0;
      const double tilt = previous ? std::abs(view.pitch_deg - previous->pitch_deg) : 120.0;
      EXPECT_GE(w.hold_s, options.waypoint_hold_s + turn / 60.0 + tilt / 60.0 + 1.0 - 1e-9);
      EXPECT_GE(w.hold_s, options.image_interval_s);
      EXPECT_EQ(w.hold_s, std::round(w.hold_s));
      EXPECT_NEAR(w.turn_s, turn / 60.0, 1e-9);
      previous = &view;
    }
    EXPECT_NEAR(f.distance_m, f.samples.back().distance_m, 1e-9);
    total += f.duration_s;
    expect_flight_safe(f, airspace);
  }
  EXPECT_NEAR(t.duration_s, total, 1e-6);

  // The paper's t1 stays selectable: transit legs at max speed, photo legs by t1.
  options.time_model = TimeModel::T1;
  const Trajectory t1 = plan_trajectory(views, tour, &airspace, home, {}, options);
  const FlightTimeModel model = FlightTimeModel::from(options);
  for (const Flight& f : t1.flights) {
    std::vector<double> at_view;
    for (const PathSample& s : f.samples) {
      if (s.view >= 0) at_view.push_back(s.distance_m);
    }
    std::vector<double> legs;
    for (std::size_t i = 1; i < at_view.size(); ++i) legs.push_back(at_view[i] - at_view[i - 1]);
    double expected = at_view.front() / 4.0 + 1.0 + (f.distance_m - at_view.back()) / 4.0;
    for (double leg : legs) expected += std::max(3.0, leg / 4.0) + 1.0;
    EXPECT_NEAR(f.duration_s, expected, 1e-6);
    EXPECT_NEAR(f.duration_s, model.t1_flight_s(at_view.front(), legs, f.distance_m - at_view.back()), 1e-6);
    EXPECT_LE(f.duration_s, options.max_flight_time_s);
  }
}

// Along a transit the height only rises and then falls (climb, cruise, descend): no dive.
void expect_no_dive(const std::vector<PathSample>& samples, std::size_t first, std::size_t last, const char* what) {
  bool descending = false;
  for (std::size_t i = first + 1; i <= last; ++i) {
    const double dz = samples[i].position.z() - samples[i - 1].position.z();
    if (dz < -1e-9) descending = true;
    if (descending) ASSERT_LE(dz, 1e-9) << what << ": climbs again at sample " << i << " after descending";
  }
}

TEST(Trajectory, TransitsClimbCruiseAndDescendWithoutDiving) {
  // Views behind the wall, below its top: the level line at their height from above home is
  // blocked, so the transit climbs over the wall (the router would go around and the spline dip).
  const auto airspace = WallAirspace::standard();
  std::vector<ViewPose> views;
  for (double y : {20.0, 50.0, 80.0}) {
    ViewPose v;
    v.position = Vec3d(80, y, 20.0 + 0.1 * y);
    v.yaw_deg = 270;
    v.pitch_deg = -20;
    views.push_back(v);
  }
  const Vec3d home(3, 3, 1);
  FlightOptions options;
  options.max_flight_time_s = 115.0;  // one or two views per flight: several transits
  const Trajectory t = plan_trajectory(views, straight_tour(views, home, &airspace), &airspace, home, {}, options);
  ASSERT_GE(t.flights.size(), 2u);
  for (const Flight& f : t.flights) {
    expect_flight_safe(f, airspace);
    std::size_t first_view = f.samples.size(), last_view = 0;
    for (std::size_t i = 0; i < f.samples.size(); ++i) {
      if (f.samples[i].view < 0) continue;
      first_view = std::min(first_view, i);
      last_view = i;
    }
    ASSERT_LT(first_view, f.samples.size());
    expect_no_dive(f.samples, 0, first_view, "the way out");
    expect_no_dive(f.samples, last_view, f.samples.size() - 1, "the way back");
    // Straight up from home, over the wall (top at 45 m), straight down to the view.
    double highest = 0.0;
    for (std::size_t i = 0; i <= first_view; ++i) highest = std::max(highest, f.samples[i].position.z());
    EXPECT_GT(highest, 45.0);
    EXPECT_LT(highest, 45.0 + 2.0 + 1e-9) << "the lowest transit height that clears the wall";
    EXPECT_NEAR(f.samples[1].position.head<2>().x(), home.x(), 1e-9);
    EXPECT_NEAR(f.samples[1].position.head<2>().y(), home.y(), 1e-9);
  }
  // In the open the transits fly level at the view's height (no needless climb).
  const Trajectory open = plan_trajectory(views, straight_tour(views, home, nullptr), nullptr, home, {}, options);
  for (const Flight& f : open.flights) {
    const PathSample* view = nullptr;
    for (const PathSample& s : f.samples) {
      if (s.view >= 0) {
        view = &s;
        break;
      }
      if (view == nullptr) EXPECT_LE(s.position.z(), views[f.views.front()].position.z() + 1e-9);
    }
    for (auto it = f.samples.rbegin(); it != f.samples.rend() && it->view < 0; ++it) {
      EXPECT_LE(it->position.z(), views[f.views.back()].position.z() + 1e-9);
    }
  }
}

TEST(Trajectory, BadInputGetsAClearError) {
  const auto airspace = WallAirspace::standard();
  const auto views = views_around_wall();
  const Vec3d home(3, 3, 1);
  const TourResult tour = straight_tour(views, home, &airspace);
  EXPECT_THROW(plan_trajectory({}, TourResult{}, &airspace, home, {}, {}), InputError);
  // Home inside the wall (a building).
  try {
    plan_trajectory(views, tour, &airspace, Vec3d(55, 50, 10), {}, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("home"), std::string::npos) << e.what();
  }
  // A battery too small to reach the farthest view and come back.
  FlightOptions tiny;
  tiny.max_flight_time_s = 20.0;
  try {
    plan_trajectory(views, tour, &airspace, home, {}, tiny);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("battery"), std::string::npos) << e.what();
  }
  // A view sealed off from home: the air box is split by a wall up to the ceiling.
  const WallAirspace sealed(Box3d(Vec3d(0, 0, 0), Vec3d(110, 110, 60)), Box3d(Vec3d(50, -10, -10), Vec3d(60, 120, 70)));
  std::vector<ViewPose> across(2);
  across[0].position = Vec3d(20, 50, 25);
  across[1].position = Vec3d(90, 50, 25);
  const TourResult across_tour = straight_tour(across, home, &sealed);
  TrajectoryOptions coarse;
  coarse.route_resolution_m = 5.0;
  try {
    plan_trajectory(across, across_tour, &sealed, home, coarse, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unreachable"), std::string::npos) << e.what();
  }
}

TEST(Trajectory, JsonRoundTrip) {
  const auto airspace = WallAirspace::standard();
  std::vector<ViewPose> views = views_around_wall();
  views.resize(6);
  const Vec3d home(3, 3, 1);
  const Trajectory t = plan_trajectory(views, straight_tour(views, home, &airspace), &airspace, home, {}, {});
  const Trajectory back = trajectory_from_json(nlohmann::json::parse(trajectory_to_json(t).dump()));
  ASSERT_EQ(back.flights.size(), t.flights.size());
  EXPECT_EQ(back.home, t.home);
  EXPECT_DOUBLE_EQ(back.duration_s, t.duration_s);
  for (std::size_t f = 0; f < t.flights.size(); ++f) {
    EXPECT_EQ(back.flights[f].views, t.flights[f].views);
    ASSERT_EQ(back.flights[f].waypoints.size(), t.flights[f].waypoints.size());
    ASSERT_EQ(back.flights[f].samples.size(), t.flights[f].samples.size());
    for (std::size_t i = 0; i < t.flights[f].waypoints.size(); ++i) {
      EXPECT_EQ(back.flights[f].waypoints[i].kind, t.flights[f].waypoints[i].kind);
      EXPECT_EQ(back.flights[f].waypoints[i].position, t.flights[f].waypoints[i].position);
    }
  }
  EXPECT_THROW(trajectory_from_json(nlohmann::json::object()), InputError);
}

// Found by fuzz_report (2026-12-24): a count or index written as a float (3.3e95) was converted by
// nlohmann's get<unsigned>() (undefined behaviour, UBSan); negative ones wrapped into huge counts.
TEST(Trajectory, JsonCountsAndIndicesMustBeIntegersInRange) {
  const auto airspace = WallAirspace::standard();
  std::vector<ViewPose> views = views_around_wall();
  views.resize(4);
  const Vec3d home(3, 3, 1);
  const nlohmann::json good =
      trajectory_to_json(plan_trajectory(views, straight_tour(views, home, &airspace), &airspace, home, {}, {}));
  ASSERT_NO_THROW(trajectory_from_json(good));
  const auto expect_rejected = [&](const char* pointer, const nlohmann::json& value, const std::string& names) {
    nlohmann::json bad = good;
    bad[nlohmann::json::json_pointer(pointer)] = value;
    try {
      trajectory_from_json(bad);
      ADD_FAILURE() << pointer << " = " << value.dump() << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("expected an integer"), std::string::npos) << e.what();
    }
  };
  expect_rejected("/flights/0/views/0", 3.33333e95, "flight 0 view");
  expect_rejected("/flights/0/views/0", -1, "flight 0 view");
  expect_rejected("/images", 1e300, "'images'");
  expect_rejected("/flights/0/images", -5, "'images'");
  expect_rejected("/flights/0/routed_legs", 2.5, "'routed_legs'");
  expect_rejected("/flights/0/waypoints/0/view", 1e40, "waypoint 'view'");
  expect_rejected("/flights/0/samples/0/6", -9.9e99, "sample view");
  nlohmann::json not_a_list = good;
  not_a_list["flights"][0]["views"] = "0 1 2";
  EXPECT_THROW(trajectory_from_json(not_a_list), InputError);
}

TEST(LegRouter, RoutesAroundTheWallSafely) {
  const auto airspace = WallAirspace::standard();
  const LegRouter router(airspace, 2.0);
  const Vec3d a(30, 40, 20), b(80, 40, 20);
  ASSERT_FALSE(airspace.is_segment_safe(a, b));
  const auto path = router.route(a, b);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->front(), a);
  EXPECT_EQ(path->back(), b);
  for (std::size_t i = 1; i < path->size(); ++i) EXPECT_TRUE(airspace.is_segment_safe((*path)[i - 1], (*path)[i]));
  EXPECT_FALSE(router.route(a, Vec3d(55, 40, 20)).has_value());  // goal inside the wall
}

TEST(Home, AutoHomeIsOnTheGroundNearTheCornerAndConfiguredHomeIsChecked) {
  const auto airspace = WallAirspace::standard();
  const Vec3d home = auto_home(airspace);
  EXPECT_TRUE(airspace.is_safe(home));
  EXPECT_LT(home.z(), 1.0);
  EXPECT_LT(home.head<2>().norm(), 3.0);
  FlightOptions configured;
  configured.home = Vec3d(55, 50, 5);
  EXPECT_THROW(resolve_home(configured, &airspace), InputError);
  configured.home = Vec3d(5, 6, 1);
  EXPECT_EQ(resolve_home(configured, &airspace), Vec3d(5, 6, 1));
}

}  // namespace
}  // namespace reconplan
