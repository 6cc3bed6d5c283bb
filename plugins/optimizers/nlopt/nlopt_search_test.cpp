#include "nlopt_search.h"

#include <gtest/gtest.h>

#include "optimize/analytic_functions.h"
#include "reconplan/optimize/view_scheduler.h"
#include "reconplan/util/error.h"
#include "optimize/scheduler_fixture.h"

namespace reconplan {
namespace {

NloptSearchOptions analytic(const std::string& algorithm, int evaluations) {
  NloptSearchOptions o;
  o.algorithm = algorithm;
  o.evaluations_per_round = evaluations;
  o.initial_step_m = 1.0;
  o.min_step_m = 1e-9;
  o.max_step_m = 4.0;
  o.trust_factor = 4.0;
  return o;
}

TEST(NloptSearch, EveryAlgorithmConvergesOnTheSphere) {
  for (const std::string& name : nlopt_algorithm_names()) {
    NloptSearch s(LocalSearchContext{}, analytic(name, 60));
    const auto r = test::drive(s, test::sphere, Vec3d(-2, 1, 0.5), 40);
    EXPECT_LT(r.best_value, 1e-5) << name;
  }
}

TEST(NloptSearch, ConvergesOnRosenbrock) {
  NloptSearch s(LocalSearchContext{}, analytic("LN_SBPLX", 400));
  const auto r = test::drive(s, test::rosenbrock, Vec3d(-1, 2, 0), 60);
  EXPECT_LT(r.best_value, 1e-3);
  EXPECT_NEAR(r.best.x(), 1.0, 0.05);
}

TEST(NloptSearch, UnknownAlgorithmsAreAConfigErrorListingTheNames) {
  try {
    NloptStrategy("LN_FOO", 6, 0.1);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("LN_FOO"), std::string::npos);
    for (const auto& name : nlopt_algorithm_names()) EXPECT_NE(what.find(name), std::string::npos) << what;
  }
}

TEST(NloptSearch, OutsidePointsArePenalisedAndTheSearchStaysInTheBox) {
  // Minimum of the sphere outside the box: the best safe point is on the face x = 0.5.
  const test::BoxAirspace box(-5.0, 0.5);
  LocalSearchContext ctx;
  ctx.airspace = &box;
  NloptSearch s(ctx, analytic("LN_SBPLX", 40));
  const auto r = test::drive(s, test::sphere, Vec3d(-3, -3, -3), 40, &box);
  EXPECT_TRUE(box.is_safe(r.best));
  EXPECT_NEAR(r.best.x(), 0.5, 0.05);
  EXPECT_NEAR(r.best.y(), -2.0, 0.05);
}

TEST(NloptScheduling, MovesLowerTheObjectiveAndResultsIgnoreTheThreadCount) {
  auto run = [](int threads, std::vector<ViewScheduler::RoundRecord>* rounds) {
    test::AnalyticProblem p(3);
    p.problem.threads = threads;
    ViewSchedulerOptions o;
    o.max_iterations = 80;
    o.convergence_threshold = 0.0;
    ViewScheduler s(o, std::make_shared<NloptStrategy>("LN_SBPLX", 6, 0.1));
    s.set_record_rounds(rounds != nullptr);
    s.setup(p.problem);
    auto result = s.solve(Termination());
    if (rounds) *rounds = s.rounds();
    for (const ViewPose& v : result.views) EXPECT_TRUE(p.airspace->is_safe(v.position));
    return result.views;
  };
  std::vector<ViewScheduler::RoundRecord> rounds;
  const auto a = run(1, &rounds);
  std::size_t moves = 0;
  for (const auto& r : rounds) {
    if (!r.moved.empty()) {
      ++moves;
      EXPECT_LT(r.objective_after, r.objective_before);
    }
    EXPECT_NEAR(r.objective_after - r.objective_before, r.predicted_change, 1e-6 * r.objective_before);
  }
  EXPECT_GT(moves, 5u);
  EXPECT_TRUE(test::same_views(a, run(2, nullptr)));
  EXPECT_TRUE(test::same_views(a, run(1, nullptr)));
}

TEST(NloptScheduling, NoAcceptedViewLeavesTheAirspaceInTightSpaces) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    test::AnalyticProblem p(seed, 20.0, /*in_streets=*/true);
    ViewSchedulerOptions o;
    o.max_iterations = 60;
    o.convergence_threshold = 0.0;
    ViewScheduler s(o, std::make_shared<NloptStrategy>("LN_BOBYQA", 6, 0.2));
    s.set_record_rounds(true);
    s.setup(p.problem);
    const auto result = s.solve(Termination());
    for (const auto& r : s.rounds())
      for (const ViewPose& v : r.new_poses) ASSERT_TRUE(p.airspace->is_safe(v.position)) << "seed " << seed;
    for (const ViewPose& v : result.views) ASSERT_TRUE(p.airspace->is_safe(v.position)) << "seed " << seed;
  }
}

}  // namespace
}  // namespace reconplan
