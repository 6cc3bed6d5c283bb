// The trajectory stage on a scene with a wall between the views (tests/tour/wall_airspace.h).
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

TEST(Trajectory, FlightSplitRespectsEveryLimit) {
  const auto airspace = WallAirspace::standard();
  const auto views = views_around_wall();
  const Vec3d home(3, 3, 1);
  const TourResult tour = straight_tour(views, home, &airspace);
  FlightOptions options;
  options.max_flight_time_s = 90.0;
  options.image_interval_s = 3.0;
  options.max_speed_mps = 4.0;
  options.waypoint_hold_s = 1.0;
  const Trajectory t = plan_trajectory(views, tour, &airspace, home, {}, options);
  ASSERT_GT(t.flights.size(), 2u);
  const FlightTimeModel model = FlightTimeModel::from(options);
  double total = 0.0;
  for (const Flight& f : t.flights) {
    EXPECT_LE(f.duration_s, options.max_flight_time_s);
    // Recompute the estimate from the samples: transit legs at max speed, photo legs by t1.
    std::vector<double> at_view;
    for (const PathSample& s : f.samples) {
      if (s.view >= 0) at_view.push_back(s.distance_m);
    }
    ASSERT_EQ(at_view.size(), f.views.size());
    std::vector<double> legs;
    for (std::size_t i = 1; i < at_view.size(); ++i) legs.push_back(at_view[i] - at_view[i - 1]);
    const double expected = model.flight_s(at_view.front(), legs, f.distance_m - at_view.back());
    EXPECT_NEAR(f.duration_s, expected, 1e-6);
    for (double leg : legs) EXPECT_GE(model.photo_leg_s(leg), options.image_interval_s + options.waypoint_hold_s);
    EXPECT_NEAR(f.distance_m, f.samples.back().distance_m, 1e-9);
    total += f.duration_s;
    expect_flight_safe(f, airspace);
  }
  EXPECT_NEAR(t.duration_s, total, 1e-6);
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
