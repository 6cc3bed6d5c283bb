#pragma once
// A small planned mission over the wall fixture, shared by the mission tests.
#include "reconplan/mission/mission_formats.h"
#include "reconplan/tour/tour_legs.h"
#include "reconplan/tour/two_opt.h"
#include "reconplan/trajectory/trajectory.h"
#include "tour/wall_airspace.h"

namespace reconplan::testing {

inline std::vector<ViewPose> fixture_views() {
  std::vector<ViewPose> views;
  int k = 0;
  for (double x : {20.0, 35.0, 75.0, 90.0}) {
    for (double y : {20.0, 50.0, 80.0}) {
      ViewPose v;
      v.position = Vec3d(x, y, 22.0 + k);
      v.yaw_deg = 30.0 * k;           // 0 .. 330
      v.pitch_deg = -90.0 + 5.0 * k;  // -90 .. -35
      views.push_back(v);
      ++k;
    }
  }
  return views;
}

inline TourResult fixture_tour(const std::vector<ViewPose>& views, const Vec3d& home, const Airspace* airspace) {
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

struct MissionFixture {
  WallAirspace airspace = WallAirspace::standard();
  std::vector<ViewPose> views = fixture_views();
  Vec3d home{3, 3, 1};
  Trajectory trajectory;
  GeodeticOrigin origin{47.3769, 8.5417, 408.0};
  EnuConverter converter{origin};  ///< decodes what the writers wrote
  std::unique_ptr<GeodeticFrame> frame = make_tangent_plane_frame(origin, "auto");

  FlightOptions flight_options;

  explicit MissionFixture(double max_flight_time_s = 480.0) {
    flight_options.max_flight_time_s = max_flight_time_s;
    flight_options.waypoint_hold_s = 1.5;
    trajectory = plan_trajectory(views, fixture_tour(views, home, &airspace), &airspace, home, {}, flight_options);
  }
  MissionContext context(bool geodetic = true) const {
    return MissionContext{views,
                          trajectory,
                          camera_preset("sony-nex7"),
                          geodetic ? frame.get() : nullptr,
                          airspace.bounds(),
                          flight_options.vehicle.horizontal_speed_mps,
                          flight_options.waypoint_hold_s,
                          flight_options.acceptance_radius_m,
                          flight_options.vehicle.yaw_rate_deg_s,
                          flight_options.gimbal};
  }
};

}  // namespace reconplan::testing
