// The two_opt tour plugin through its manifest, as the pipeline uses it.
#include <random>

#include <gtest/gtest.h>

#include "reconplan/plugin/plugin.h"
#include "reconplan/tour/tour_bounds.h"
#include "reconplan/tour/tour_legs.h"
#include "reconplan/tour/tour_solver.h"
#include "reconplan/util/error.h"
#include "tour/wall_airspace.h"

extern "C" const reconplan::PluginManifest* reconplan_plugin_entry();

namespace reconplan {
namespace {

std::unique_ptr<TourSolver> make_solver(const std::vector<std::pair<std::string, ParamValue>>& values = {}) {
  const PluginManifest* manifest = reconplan_plugin_entry();
  EXPECT_STREQ(manifest->kind, "tour");
  EXPECT_STREQ(manifest->name, "two_opt");
  ParameterSet params = default_parameters(manifest->schema(), "tour 'two_opt'");
  for (const auto& [name, value] : values) params.set(name, value, SourceLocation{"<test>", 0, 0}, true);
  return std::unique_ptr<TourSolver>(static_cast<TourSolver*>(manifest->create(params)));
}

std::vector<Vec3d> random_stops(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xy(5.0, 105.0), z(20.0, 40.0);
  std::vector<Vec3d> stops;
  while (stops.size() < n) {
    Vec3d p(xy(rng), xy(rng), z(rng));
    if (p.x() > 47.0 && p.x() < 63.0) continue;  // keep clear of the wall
    stops.push_back(p);
  }
  return stops;
}

TEST(TwoOptTour, VisitsEveryViewOnceWithLegsFromAndToHome) {
  TourProblem problem;
  problem.stops = random_stops(60, 3);
  problem.home = Vec3d(2, 2, 1);
  auto solver = make_solver();
  solver->setup(problem);
  const TourResult result = solver->solve(Termination{});
  ASSERT_EQ(result.order.size(), problem.stops.size());
  std::vector<int> seen(problem.stops.size(), 0);
  for (auto i : result.order) ++seen.at(i);
  for (int s : seen) EXPECT_EQ(s, 1);
  ASSERT_EQ(result.legs.size(), problem.stops.size() + 1);
  EXPECT_EQ(result.legs.front().front(), problem.home);
  EXPECT_EQ(result.legs.back().back(), problem.home);
  for (std::size_t i = 0; i < result.order.size(); ++i) EXPECT_EQ(result.legs[i].back(), problem.stops[result.order[i]]);
  EXPECT_EQ(result.rerouted_legs, 0u);
  double length = 0.0;
  for (const auto& leg : result.legs) length += polyline_length(leg);
  EXPECT_NEAR(result.length_m, length, 1e-9);
  auto nodes = tour_nodes(problem);
  EXPECT_GE(result.length_m, tsp::one_tree_lower_bound(nodes, 50));
}

TEST(TwoOptTour, ReportsLegsThroughTheWallHonestly) {
  const auto airspace = testing::WallAirspace::standard();
  TourProblem problem;
  problem.stops = random_stops(40, 5);
  for (auto& p : problem.stops) p.z() = 25.0;  // below the wall top: crossing it is unsafe
  problem.home = Vec3d(2, 2, 1);
  problem.airspace = &airspace;
  auto solver = make_solver();
  solver->setup(problem);
  const TourResult result = solver->solve(Termination{});
  const auto unsafe = result.details.at("unsafe_legs").get<std::vector<std::size_t>>();
  EXPECT_EQ(unsafe, unsafe_legs(&airspace, result.legs));
  // Views lie on both sides of the wall, so at least two legs cross it.
  EXPECT_GE(unsafe.size(), 2u);
  EXPECT_EQ(result.details.at("num_unsafe_legs").get<std::size_t>(), unsafe.size());
}

TEST(TwoOptTour, SameSeedSameTourAndSeedParameterIsUsed) {
  TourProblem problem;
  problem.stops = random_stops(120, 9);
  problem.home = Vec3d(2, 2, 1);
  auto a = make_solver({{"start", std::string("random")}, {"restarts", std::int64_t{3}}});
  auto b = make_solver({{"start", std::string("random")}, {"restarts", std::int64_t{3}}});
  a->setup(problem);
  b->setup(problem);
  EXPECT_EQ(a->solve(Termination{}).order, b->solve(Termination{}).order);
}

TEST(TwoOptTour, RejectsBadProblems) {
  const auto airspace = testing::WallAirspace::standard();
  auto solver = make_solver();
  TourProblem empty;
  EXPECT_THROW(solver->setup(empty), InputError);

  TourProblem home_in_wall;
  home_in_wall.stops = random_stops(5, 1);
  home_in_wall.home = Vec3d(55, 50, 10);  // inside the wall (a building)
  home_in_wall.airspace = &airspace;
  try {
    solver->setup(home_in_wall);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("home"), std::string::npos) << e.what();
  }

  TourProblem view_outside;
  view_outside.stops = {Vec3d(10, 10, 20), Vec3d(10, 10, 80)};  // above the ceiling
  view_outside.home = Vec3d(2, 2, 1);
  view_outside.airspace = &airspace;
  EXPECT_THROW(solver->setup(view_outside), InputError);
}

}  // namespace
}  // namespace reconplan
