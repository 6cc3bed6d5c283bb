#include "reconplan/optimize/simplex_search.h"

#include <gtest/gtest.h>

#include "analytic_functions.h"

namespace reconplan {
namespace {

using test::drive;

SimplexSearchOptions analytic_options() {
  SimplexSearchOptions o;
  o.initial_edge_m = 1.0;
  o.min_edge_m = 1e-12;  // no re-creation: plain Nelder-Mead
  o.max_edge_m = 1e6;
  return o;
}

TEST(SimplexSearch, ConvergesOnTheSphere) {
  std::mt19937_64 rng(3);
  SimplexSearch s(Vec3d(-4, 5, 0), LocalSearchContext{}, analytic_options(), rng);
  const auto r = drive(s, test::sphere, Vec3d(-4, 5, 0), 400);
  EXPECT_LT(r.best_value, 1e-8);
  EXPECT_NEAR(r.best.x(), 1.0, 1e-3);
  EXPECT_NEAR(r.best.y(), -2.0, 1e-3);
  EXPECT_NEAR(r.best.z(), 3.0, 1e-3);
}

TEST(SimplexSearch, ConvergesOnRosenbrock) {
  std::mt19937_64 rng(5);
  SimplexSearch s(Vec3d(-1, 2, 0), LocalSearchContext{}, analytic_options(), rng);
  const auto r = drive(s, test::rosenbrock, Vec3d(-1, 2, 0), 4000);
  EXPECT_LT(r.best_value, 1e-6);
  EXPECT_NEAR(r.best.x(), 1.0, 1e-2);
  EXPECT_NEAR(r.best.z(), 1.0, 2e-2);
}

TEST(SimplexSearch, InitialSimplexIsARegularTetrahedronAroundTheView) {
  std::mt19937_64 rng(11);
  const Vec3d c(10, 20, 30);
  SimplexSearch s(c, LocalSearchContext{}, analytic_options(), rng);
  const auto& v = s.vertices();
  Vec3d centroid = Vec3d::Zero();
  for (const auto& p : v) centroid += p / 4.0;
  EXPECT_LT((centroid - c).norm(), 1e-9);
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) EXPECT_NEAR((v[i] - v[j]).norm(), 1.0, 1e-9);
  // Different streams give differently oriented simplices.
  std::mt19937_64 other(12);
  SimplexSearch t(c, LocalSearchContext{}, analytic_options(), other);
  EXPECT_GT((t.vertices()[0] - v[0]).norm(), 1e-6);
}

TEST(SimplexSearch, StaysInsideAConvexAirspaceAndSettlesOnItsBoundary) {
  // The minimum of the sphere (1, −2, 3) lies outside the box [−5, 0.5]³: the simplex must end on
  // the face x = 0.5 near (0.5, −2, 0.5) without a vertex ever leaving the box.
  const test::BoxAirspace box(-5.0, 0.5);
  LocalSearchContext ctx;
  ctx.airspace = &box;
  std::mt19937_64 rng(2);
  SimplexSearch s(Vec3d(-3, -3, -3), ctx, analytic_options(), rng);
  Vec3d pos(-3, -3, -3);
  double best = test::sphere(pos);
  for (int round = 0; round < 600; ++round) {
    std::mt19937_64 r(round);
    s.begin_round(pos, r);
    for (auto pts = s.ask(); !pts.empty(); pts = s.ask()) {
      std::vector<CandidateCost> costs(pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i) {
        costs[i].clearance = box.clearance(pts[i]);
        costs[i].cost = costs[i].clearance > 0 ? test::sphere(pts[i]) : std::numeric_limits<double>::infinity();
        if (costs[i].cost < best) { best = costs[i].cost; pos = pts[i]; }
      }
      s.tell(costs);
    }
    for (const Vec3d& v : s.vertices()) ASSERT_TRUE(box.is_safe(v)) << "round " << round << ": " << v.transpose();
  }
  EXPECT_NEAR(pos.x(), 0.5, 1e-3);
  EXPECT_NEAR(pos.y(), -2.0, 1e-3);
  EXPECT_NEAR(pos.z(), 0.5, 1e-3);
}

class SimplexSteps : public ::testing::TestWithParam<int> {};

TEST_P(SimplexSteps, ReachBoundsEveryAskedPoint) {
  std::mt19937_64 rng(9);
  SimplexSearchOptions o = analytic_options();
  o.steps_per_round = GetParam();
  SimplexSearch s(Vec3d::Zero(), LocalSearchContext{}, o, rng);
  Vec3d pos = Vec3d::Zero();
  for (int round = 0; round < 200; ++round) {
    const double reach = s.reach_m(pos);
    std::mt19937_64 r(round);
    s.begin_round(pos, r);
    double best = std::numeric_limits<double>::infinity();
    for (auto pts = s.ask(); !pts.empty(); pts = s.ask()) {
      std::vector<CandidateCost> costs(pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i) {
        EXPECT_LE((pts[i] - pos).norm(), reach + 1e-9);
        costs[i].cost = test::rosenbrock(pts[i] * 0.3);
        costs[i].clearance = 1.0;
        if (costs[i].cost < best) best = costs[i].cost;
      }
      s.tell(costs);
    }
    // The view moves to the best vertex only now and then (as when candidates are rejected).
    if (round % 3 == 0) pos = s.vertices()[0];
  }
}

TEST_P(SimplexSteps, ConvergesOnRosenbrockWithFewerEvaluationsPerStep) {
  SimplexSearchOptions o = analytic_options();
  o.steps_per_round = GetParam();
  std::mt19937_64 rng(5);
  SimplexSearch s(Vec3d(-1, 2, 0), LocalSearchContext{}, o, rng);
  const auto r = test::drive(s, test::rosenbrock, Vec3d(-1, 2, 0), 4000 / GetParam());
  EXPECT_LT(r.best_value, 1e-6) << GetParam() << " steps per round";
}

INSTANTIATE_TEST_SUITE_P(Steps, SimplexSteps, ::testing::Values(1, 3));

TEST_P(SimplexSteps, SpeculativeTrialsTakeTheSameStepsInOneAskPerRound) {
  // Two searches from the same stream, one asking its trial points speculatively: after every
  // round their vertices are bit for bit the same, inside a box airspace that cuts some trials.
  const test::BoxAirspace airspace(-3.0, 0.8);  // Rosenbrock's minimum (1, 1, 1) lies outside
  const LocalSearchContext ctx{&airspace, 1.0};
  SimplexSearchOptions plain = analytic_options(), speculative = analytic_options();
  plain.steps_per_round = speculative.steps_per_round = GetParam();
  speculative.speculative_trials = true;
  std::mt19937_64 rng_a(21), rng_b(21);
  SimplexSearch a(Vec3d(-1, 0.5, 0), ctx, plain, rng_a), b(Vec3d(-1, 0.5, 0), ctx, speculative, rng_b);
  auto run_round = [&](SimplexSearch& s, const Vec3d& pos, int round, std::size_t& asks, std::size_t& evaluations) {
    std::mt19937_64 r(round);
    s.begin_round(pos, r);
    for (auto pts = s.ask(); !pts.empty(); pts = s.ask()) {
      ++asks;
      std::vector<CandidateCost> costs(pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i) {
        costs[i].clearance = airspace.clearance(pts[i]);
        costs[i].cost = costs[i].clearance > 0 ? test::rosenbrock(pts[i]) : std::numeric_limits<double>::infinity();
        evaluations += costs[i].clearance > 0;
      }
      s.tell(costs);
    }
  };
  Vec3d pos(-1, 0.5, 0);
  std::size_t asks_a = 0, asks_b = 0, evals_a = 0, evals_b = 0;
  for (int round = 0; round < 300; ++round) {
    run_round(a, pos, round, asks_a, evals_a);
    run_round(b, pos, round, asks_b, evals_b);
    for (int i = 0; i < 4; ++i) ASSERT_EQ(a.vertices()[i], b.vertices()[i]) << "round " << round << " vertex " << i;
    pos = a.vertices()[0];
  }
  EXPECT_EQ(a.resets(), b.resets());
  if (GetParam() == 1) {
    EXPECT_EQ(asks_b, 300u);  // one backend call per round
    EXPECT_GT(asks_a, 2 * asks_b);
  } else {
    EXPECT_LT(asks_b, asks_a);
  }
  EXPECT_GT(evals_b, evals_a);
}

TEST(SimplexSearch, ACollapsedSimplexIsRecreatedAroundTheView) {
  SimplexSearchOptions o;
  o.initial_edge_m = 1.0;
  o.min_edge_m = 0.05;
  o.max_edge_m = 100.0;
  std::mt19937_64 rng(4);
  SimplexSearch s(Vec3d::Zero(), LocalSearchContext{}, o, rng);
  // A flat objective never improves: contractions/shrinks collapse the simplex.
  test::drive(s, [](const Vec3d&) { return 1.0; }, Vec3d::Zero(), 200);
  EXPECT_GT(s.resets(), 0u);
}

}  // namespace
}  // namespace reconplan
