// The ompl tour plugin on a scene with a wall between the views.
#include <random>

#include <gtest/gtest.h>

#include "reconplan/plugin/plugin.h"
#include "reconplan/tour/tour_legs.h"
#include "reconplan/tour/tour_solver.h"
#include "reconplan/trajectory/trajectory.h"
#include "reconplan/util/error.h"
#include "tour/wall_airspace.h"

extern "C" const reconplan::PluginManifest* reconplan_plugin_entry();

namespace reconplan {
namespace {

using testing::WallAirspace;

std::unique_ptr<TourSolver> make_solver(const std::string& planner = "LazyPRMstar", double query_time_s = 2.0) {
  const PluginManifest* manifest = reconplan_plugin_entry();
  EXPECT_STREQ(manifest->kind, "tour");
  EXPECT_STREQ(manifest->name, "ompl");
  ParameterSet params = default_parameters(manifest->schema(), "tour 'ompl'");
  params.set("planner", planner, SourceLocation{"<test>", 0, 0}, true);
  params.set("query_time_s", query_time_s, SourceLocation{"<test>", 0, 0}, true);
  return std::unique_ptr<TourSolver>(static_cast<TourSolver*>(manifest->create(params)));
}

std::vector<ViewPose> views_around_wall() {
  std::vector<ViewPose> views;
  for (double x : {25.0, 40.0, 70.0, 85.0}) {
    for (double y = 20.0; y <= 80.0; y += 20.0) {
      ViewPose v;
      v.position = Vec3d(x, y, 25.0);
      v.yaw_deg = x < 55 ? 90 : 270;
      v.pitch_deg = -20;
      views.push_back(v);
    }
  }
  return views;
}

TourProblem problem_for(const std::vector<ViewPose>& views, const Airspace* airspace) {
  TourProblem problem;
  for (const auto& v : views) problem.stops.push_back(v.position);
  problem.home = Vec3d(3, 3, 1);
  problem.airspace = airspace;
  problem.seed = 7;
  return problem;
}

void check_result(const TourProblem& problem, const TourResult& result, const Airspace& airspace) {
  ASSERT_EQ(result.order.size(), problem.stops.size());
  ASSERT_EQ(result.legs.size(), problem.stops.size() + 1);
  Vec3d previous = problem.home;
  double length = 0.0;
  for (std::size_t i = 0; i <= result.order.size(); ++i) {
    const Vec3d next = i < result.order.size() ? problem.stops[result.order[i]] : problem.home;
    const auto& leg = result.legs[i];
    EXPECT_LT((leg.front() - previous).norm(), 1e-9) << "leg " << i;
    EXPECT_LT((leg.back() - next).norm(), 1e-9) << "leg " << i;
    for (std::size_t k = 1; k < leg.size(); ++k) {
      EXPECT_TRUE(airspace.is_segment_safe(leg[k - 1], leg[k])) << "leg " << i << " segment " << k;
    }
    length += polyline_length(leg);
    previous = next;
  }
  EXPECT_NEAR(result.length_m, length, 1e-6);
  EXPECT_EQ(result.details.at("num_unsafe_legs").get<std::size_t>(), 0u);
}

TEST(OmplTour, LegsAndSplineStayInsideTheAirspace) {
  const auto airspace = WallAirspace::standard();
  const auto views = views_around_wall();
  const TourProblem problem = problem_for(views, &airspace);
  auto solver = make_solver();
  solver->setup(problem);
  const TourResult result = solver->solve(Termination{});
  check_result(problem, result, airspace);
  // The views on both sides of the wall are joined by at least two planned legs.
  EXPECT_GE(result.rerouted_legs, 2u);
  EXPECT_GT(result.details.at("roadmap_vertices").get<std::size_t>(), 0u);

  // The final spline through these legs is inside the airspace too.
  const Trajectory t = plan_trajectory(views, result, &airspace, problem.home, {}, {});
  for (const Flight& f : t.flights) {
    for (std::size_t i = 1; i < f.samples.size(); ++i) {
      ASSERT_TRUE(airspace.is_segment_safe(f.samples[i - 1].position, f.samples[i].position)) << "sample " << i;
    }
  }
  EXPECT_EQ(t.images, views.size());
}

TEST(OmplTour, SingleQueryPlannerAlsoGivesSafeLegs) {
  const auto airspace = WallAirspace::standard();
  auto views = views_around_wall();
  views.resize(8);
  views.push_back(views_around_wall().back());  // one view beyond the wall
  const TourProblem problem = problem_for(views, &airspace);
  auto solver = make_solver("RRTConnect", 1.0);
  solver->setup(problem);
  const TourResult result = solver->solve(Termination{});
  check_result(problem, result, airspace);
  EXPECT_GE(result.rerouted_legs, 2u);
}

TEST(OmplTour, UnknownPlannerAndUnreachableViewsAreClearErrors) {
  const PluginManifest* manifest = reconplan_plugin_entry();
  const auto node = parse_yaml_string("planner: RRTconect\n", "tour.yaml");
  EXPECT_THROW(bind_parameters(manifest->schema(), node, "tour 'ompl'"), ConfigError);

  // A wall from the ground to the ceiling: views on the far side cannot be reached.
  const WallAirspace sealed(Box3d(Vec3d(0, 0, 0), Vec3d(110, 110, 60)), Box3d(Vec3d(50, -10, -10), Vec3d(60, 120, 70)));
  std::vector<ViewPose> views(2);
  views[0].position = Vec3d(20, 50, 25);
  views[1].position = Vec3d(90, 50, 25);
  auto solver = make_solver("LazyPRMstar", 0.2);
  solver->setup(problem_for(views, &sealed));
  try {
    solver->solve(Termination{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unreachable"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace reconplan
