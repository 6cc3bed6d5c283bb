#include "reconplan/optimize/view_scheduler.h"

#include <algorithm>
#include <mutex>

#include <gtest/gtest.h>

#include "reconplan/config/config_node.h"
#include "reconplan/optimize/simplex_search.h"
#include "reconplan/util/error.h"
#include "scheduler_fixture.h"

namespace reconplan {
namespace {

using test::AnalyticProblem;

std::shared_ptr<const LocalSearchStrategy> simplex() { return std::make_shared<SimplexStrategy>(0.1); }

ViewSchedulerOptions limited(std::uint64_t iterations) {
  ViewSchedulerOptions o;
  o.max_iterations = iterations;
  o.convergence_threshold = 0.0;  // run the full budget
  return o;
}

class AcceptedMoves : public ::testing::TestWithParam<SimplexStrategy::Speculation> {};

TEST_P(AcceptedMoves, EveryAcceptedMoveLowersTheObjectiveWhenItIsAccepted) {
  AnalyticProblem p;
  ViewSchedulerOptions o = limited(150);
  o.max_views_per_set = 1;  // one move per round: the round's change is the move's change
  ViewScheduler s(o, std::make_shared<SimplexStrategy>(0.1, 0.002, 1.0, 1, GetParam()));
  s.set_record_rounds(true);
  s.setup(p.problem);
  const double initial = p.backend->objective();
  const auto result = s.solve(Termination());
  std::size_t moves = 0;
  for (const auto& r : s.rounds()) {
    ASSERT_EQ(r.set.size(), 1u);
    if (r.moved.empty()) {
      EXPECT_NEAR(r.objective_after, r.objective_before, 1e-6 * r.objective_before);
    } else {
      ++moves;
      EXPECT_LT(r.objective_after, r.objective_before);
      EXPECT_NEAR(r.objective_after - r.objective_before, r.predicted_change, 1e-6 * r.objective_before);
    }
  }
  EXPECT_GT(moves, 20u);
  EXPECT_LT(result.history.back().objective, initial);
  EXPECT_EQ(result.iterations, 150u);
  EXPECT_EQ(result.termination_reason, "max_iterations");
}

INSTANTIATE_TEST_SUITE_P(Speculation, AcceptedMoves,
                         ::testing::Values(SimplexStrategy::Speculation::Off, SimplexStrategy::Speculation::On));

TEST(SimplexStrategy, AutoSpeculatesOnlyForBackendsPreferringWideBatches) {
  const SimplexStrategy strategy(0.1, 0.002, 1.0, 1, SimplexStrategy::Speculation::Auto);
  for (bool wide : {false, true}) {
    LocalSearchContext ctx;
    ctx.max_view_distance_m = 50.0;
    ctx.wide_batches = wide;
    std::mt19937_64 rng(4);
    auto search = strategy.create(Vec3d(0, 0, 30), ctx, rng);
    search->begin_round(Vec3d(0, 0, 30), rng);
    const std::size_t asked = search->ask().size();
    if (wide) EXPECT_GT(asked, 4u); else EXPECT_EQ(asked, 4u);  // vertices (+ trial points)
  }
}

TEST(ViewScheduler, IndependentSetsAreFarApartAndTheirGainsAddUp) {
  AnalyticProblem p;
  ViewScheduler s(limited(200), simplex());
  s.set_record_rounds(true);
  s.setup(p.problem);
  s.solve(Termination());
  std::size_t multi = 0;
  for (const auto& r : s.rounds()) {
    if (r.set.size() > 1) ++multi;
    // Gains of views that see disjoint samples add up exactly.
    EXPECT_NEAR(r.objective_after - r.objective_before, r.predicted_change, 1e-6 * r.objective_before);
  }
  EXPECT_GT(multi, 10u) << "the 3 x 3 grid 50 m apart with d_max 30 m has independent views";
}

TEST(ViewScheduler, RelaxedSetsAreSpacedByTheirDistanceNotByTwiceDmax) {
  auto run = [](Independence mode, double spacing) {
    AnalyticProblem p;
    ViewSchedulerOptions o = limited(270);
    o.independence = mode;
    o.relaxed_spacing_m = spacing;
    ViewScheduler s(o, simplex());
    s.set_record_rounds(true);
    s.setup(p.problem);
    const double initial = p.backend->objective();
    const auto result = s.solve(Termination());
    double mean_set = 0.0;
    for (const auto& r : s.rounds()) mean_set += static_cast<double>(r.set.size()) / s.rounds().size();
    EXPECT_LT(result.history.back().objective, initial);  // moves judged together still make progress
    return std::make_pair(mean_set, result.details);
  };
  // The fake backend is not "wide": auto means exact there.
  const auto [exact_set, exact_details] = run(Independence::Auto, 0.0);
  EXPECT_EQ(exact_details["independence"], "exact");
  // 3 x 3 views 50 m apart, d_max 30 m: exact sets need > 60 m plus the simplex reaches, relaxed
  // sets (spacing d_max / 2) may hold all nine views.
  const auto [relaxed_set, relaxed_details] = run(Independence::Relaxed, 0.0);
  EXPECT_EQ(relaxed_details["independence"], "relaxed");
  EXPECT_DOUBLE_EQ(relaxed_details["relaxed_spacing_m"].get<double>(), 15.0);
  EXPECT_GT(relaxed_set, 2.0 * exact_set);
  // A spacing larger than the whole grid leaves one view per set.
  const auto [single_set, single_details] = run(Independence::Relaxed, 500.0);
  EXPECT_NEAR(single_set, 1.0, 1e-9);
}

TEST(ViewScheduler, NoAcceptedViewEverLeavesTheAirspace) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    AnalyticProblem p(seed, 30.0, /*in_streets=*/true);
    ViewSchedulerOptions o = limited(90);
    o.boundary_margin_m = 1.0;
    ViewScheduler s(o, std::make_shared<SimplexStrategy>(0.2));  // 6 m simplices in 8 m streets
    s.set_record_rounds(true);
    s.setup(p.problem);
    const auto result = s.solve(Termination());
    std::size_t moves = 0;
    for (const auto& r : s.rounds()) {
      for (const ViewPose& v : r.new_poses) {
        ++moves;
        ASSERT_TRUE(p.airspace->is_safe(v.position)) << "seed " << seed << ": " << v.position.transpose();
      }
    }
    for (const ViewPose& v : result.views) ASSERT_TRUE(p.airspace->is_safe(v.position)) << "seed " << seed;
    EXPECT_GT(moves, 0u);
  }
}

TEST(ViewScheduler, SameSeedSameResultWhateverTheThreadCount) {
  auto run = [](std::uint64_t seed, int threads) {
    AnalyticProblem p(seed);
    p.problem.threads = threads;
    ViewScheduler s(limited(120), simplex());
    s.setup(p.problem);
    return s.solve(Termination()).views;
  };
  const auto a = run(7, 1);
  EXPECT_TRUE(test::same_views(a, run(7, 2)));
  EXPECT_TRUE(test::same_views(a, run(7, 1)));
  EXPECT_FALSE(test::same_views(a, run(8, 1)));
}

/// Records the points of every clearance query of the airspace it wraps (the scheduler asks from
/// several threads).
class RecordingAirspace final : public Airspace {
 public:
  explicit RecordingAirspace(const Airspace& inner) : inner_(inner) {}
  bool is_safe(const Vec3d& p) const override { return inner_.is_safe(p); }
  double clearance(const Vec3d& p) const override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      points_.push_back(p);
    }
    return inner_.clearance(p);
  }
  Box3d bounds() const override { return inner_.bounds(); }
  double ground_height(const Vec2d& xy) const override { return inner_.ground_height(xy); }
  std::string description() const override { return inner_.description(); }
  std::vector<Vec3d> points() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return points_;
  }

 private:
  const Airspace& inner_;
  mutable std::mutex mutex_;
  mutable std::vector<Vec3d> points_;
};

// The simplex vertices are asked for again every round, and the airspace does not change: their
// clearance is measured once, not once per round (on a GPU plan the clearance queries were most
// of the host's time).
TEST(ViewScheduler, MeasuresTheClearanceOfEachPointOnce) {
  AnalyticProblem p;
  RecordingAirspace recording(*p.airspace);
  p.problem.airspace = &recording;
  ViewScheduler s(limited(300), simplex());
  s.setup(p.problem);
  const auto result = s.solve(Termination());
  std::vector<Vec3d> points = recording.points();
  const std::size_t measured = points.size();
  auto lexicographic = [](const Vec3d& a, const Vec3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(points.begin(), points.end(), lexicographic);
  const auto repeated = measured - static_cast<std::size_t>(std::unique(points.begin(), points.end()) - points.begin());
  EXPECT_EQ(repeated, 0u);
  // Every round re-evaluates its views' four vertices: most evaluated points were measured before.
  EXPECT_GT(measured, 0u);
  EXPECT_LT(measured, result.candidate_evaluations / 2) << measured << " queries, " << result.candidate_evaluations
                                                        << " evaluations";
}

// The pipeline sets the initial views for their figures before the optimizer starts: the
// scheduler reuses that state (a full rebuild costs most of a minute per 0.1 km² of city) and
// rebuilds only when the backend holds anything else; the result is the same either way.
TEST(ViewScheduler, ReusesTheInitialViewsTheBackendAlreadyHolds) {
  AnalyticProblem fresh;
  ViewScheduler a(limited(120), simplex());
  a.setup(fresh.problem);
  const auto expected = a.solve(Termination());
  EXPECT_EQ(fresh.backend->set_views_calls(), 1u);

  AnalyticProblem preset;
  preset.backend->set_views(preset.problem.initial_views);
  ViewScheduler b(limited(120), simplex());
  b.setup(preset.problem);
  EXPECT_EQ(preset.backend->set_views_calls(), 1u) << "the views the backend held were set again";
  EXPECT_TRUE(test::same_views(b.solve(Termination()).views, expected.views));

  AnalyticProblem other;
  std::vector<ViewPose> moved = other.problem.initial_views;
  moved[4].position.x() += 1.0;
  other.backend->set_views(moved);
  ViewScheduler c(limited(120), simplex());
  c.setup(other.problem);
  EXPECT_EQ(other.backend->set_views_calls(), 2u) << "a backend holding other views must be set";
  EXPECT_TRUE(test::same_views(c.solve(Termination()).views, expected.views));
}

TEST(ViewScheduler, StopsWhenTheGainOverTheWindowIsSmall) {
  AnalyticProblem p;
  ViewSchedulerOptions o;
  o.convergence_window = 30;
  o.convergence_threshold = 1e-3;
  o.max_iterations = 20000;
  ViewScheduler s(o, simplex());
  s.setup(p.problem);
  const auto result = s.solve(Termination());
  EXPECT_EQ(result.termination_reason, "converged");
  EXPECT_LT(result.iterations, 20000u);
  EXPECT_GE(result.history.size(), 2u);
  EXPECT_LE(result.history.back().objective, result.history.front().objective);
  EXPECT_TRUE(result.details.contains("final"));
}

// With relaxed sets of all nine views one round exceeds a window of 5 iterations: convergence is
// still judged over two rounds at least, and never on a window over which O rose.
TEST(ViewScheduler, ConvergenceOfWideRoundsIsJudgedOverTwoRoundsWhereORoseNot) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    AnalyticProblem p(seed);
    ViewSchedulerOptions o;
    o.independence = Independence::Relaxed;
    o.convergence_window = 5;
    o.convergence_threshold = 1e-3;
    o.max_iterations = 20000;
    ViewScheduler s(o, simplex());
    s.set_record_rounds(true);
    s.setup(p.problem);
    const auto result = s.solve(Termination());
    ASSERT_EQ(result.termination_reason, "converged") << "seed " << seed;
    const auto& rounds = s.rounds();
    ASSERT_GE(rounds.size(), 2u);
    EXPECT_GT(rounds.back().set.size(), o.convergence_window);  // one round is wider than the window
    const double last_two = rounds[rounds.size() - 2].objective_before - rounds.back().objective_after;
    EXPECT_GE(last_two, 0.0) << "seed " << seed;
    EXPECT_LE(last_two, o.convergence_threshold * std::abs(rounds.back().objective_after)) << "seed " << seed;
  }
}

// Six views bunched in a corner of a 30 × 30 m ground that, spread out, they cover completely
// (O = 0). The backend adds rounding noise of 1e-10 to O and to every ΔO and lets O's error grow
// by 1e-11 with every update, as floating-point sums do: once only noise is left (views still
// move, by noise), the run converges instead of going on until its iteration limit.
TEST(ViewScheduler, ConvergesWhenOnlyRoundingNoiseIsLeft) {
  test::AnalyticBackend backend(test::AnalyticBackend::ground_grid(30.0, 3.0), test::kTestDmax);
  backend.set_rounding_noise(1e-10, 1e-11);
  MinDistanceAirspace airspace(test::ground_mesh(0.0f, 30.0f), MinDistanceAirspaceOptions{});
  OptimizationProblem problem;
  problem.backend = &backend;
  problem.airspace = &airspace;
  problem.max_view_distance_m = test::kTestDmax;
  problem.scene_bounds = Box3d(Vec3d(0, 0, 0), Vec3d(30, 30, 10));
  problem.samples = &backend.samples();
  for (double y : {2.0, 5.0}) {
    for (double x : {2.0, 5.0, 8.0}) problem.initial_views.push_back(ViewPose{Vec3d(x, y, 12.0), 0.0, -90.0});
  }
  ViewSchedulerOptions o;
  o.max_iterations = 20000;
  ViewScheduler s(o, simplex());
  s.setup(problem);
  ASSERT_GT(backend.exact_objective(), 1.0);  // the far corner starts unseen
  const auto result = s.solve(Termination());
  EXPECT_EQ(result.termination_reason, "converged");
  EXPECT_LT(result.iterations, o.max_iterations);
  EXPECT_LT(backend.exact_objective(), 1e-6);  // converged at the optimum, not before it
}

// reevaluated_orientation = keep re-evaluates the simplex vertices with the orientation found in the
// previous round: on the analytic backend (whose ΔO ignores the orientation) the run is the same,
// with a fraction of the orientation searches.
TEST(ViewScheduler, KeptOrientationsReevaluateVerticesWithoutASearch) {
  auto run = [](bool keep, std::uint64_t* searched) {
    AnalyticProblem p;
    ViewSchedulerOptions o = limited(180);
    o.reevaluated_orientation = keep ? ReevaluatedOrientation::Keep : ReevaluatedOrientation::Search;
    ViewScheduler s(o, simplex());
    s.setup(p.problem);
    auto views = s.solve(Termination()).views;
    *searched = p.backend->searched_queries();
    return views;
  };
  std::uint64_t searched_again = 0, searched_kept = 0;
  const auto again = run(false, &searched_again);
  const auto kept = run(true, &searched_kept);
  EXPECT_TRUE(test::same_views(again, kept));
  EXPECT_GT(searched_again, 0u);
  EXPECT_LT(searched_kept, searched_again / 2);  // four vertices of ~six points a round are known
  // auto keeps only on backends that prefer wide batches; the analytic one does not.
  AnalyticProblem p;
  ViewScheduler s(limited(180), simplex());
  s.setup(p.problem);
  EXPECT_EQ(s.solve(Termination()).details["reevaluated_orientation"], "search");
  EXPECT_EQ(p.backend->searched_queries(), searched_again);
}

TEST(ViewScheduler, HonoursTheExternalTermination) {
  AnalyticProblem p;
  ViewScheduler s(ViewSchedulerOptions{}, simplex());
  s.setup(p.problem);
  const auto result = s.solve(Termination(0.0));
  EXPECT_EQ(result.termination_reason, "time_limit");
  EXPECT_EQ(result.views.size(), p.problem.initial_views.size());
}

TEST(ViewScheduler, AdaptationAddsViewsUntilTheTargetAndRemovesUselessOnes) {
  AnalyticProblem p;
  p.problem.initial_views.resize(2);  // far too few views for the block
  ViewPose useless;                    // sees no sample at all: removing it costs nothing
  useless.position = Vec3d(-8, -8, 100);
  p.problem.initial_views.push_back(useless);
  ViewSchedulerOptions o;
  o.adapt_view_count = true;
  o.target_fraction = 0.6;
  o.max_views = 24;
  o.adapt_interval = 5;
  o.max_iterations = 250;
  o.convergence_window = 40;
  ViewScheduler s(o, simplex());
  s.setup(p.problem);
  const double initial_fraction = p.backend->figures().fraction_h_ge_hmax;
  const auto result = s.solve(Termination());
  const auto f = p.backend->figures();
  EXPECT_LT(initial_fraction, 0.2);
  EXPECT_GT(result.views.size(), 3u);
  EXPECT_LE(result.views.size(), 24u);
  EXPECT_TRUE(f.fraction_h_ge_hmax >= 0.6 || result.views.size() == 24u) << f.fraction_h_ge_hmax;
  for (const ViewPose& v : result.views) {
    EXPECT_GT((v.position - useless.position).norm(), 1e-9) << "the useless view should have been removed";
    EXPECT_TRUE(p.airspace->is_safe(v.position));
  }
  EXPECT_EQ(result.details.at("final_view_count").get<std::size_t>(), result.views.size());
}

TEST(ViewScheduler, InitialViewsOutsideTheAirspaceAreLiftedOrRejected) {
  AnalyticProblem p;
  p.problem.initial_views[0].position = Vec3d(63, 63, 10);  // inside a building
  ViewScheduler s(limited(1), simplex());
  s.setup(p.problem);
  const ViewPose v = p.backend->view(0);
  EXPECT_TRUE(p.airspace->is_safe(v.position));
  EXPECT_NEAR(v.position.x(), 63.0, 1e-12);
  EXPECT_GT(v.position.z(), 22.5);

  AnalyticProblem q;
  q.problem.initial_views[0].position = Vec3d(500, 63, 10);  // far outside the bounds
  ViewScheduler t(limited(1), simplex());
  EXPECT_THROW(t.setup(q.problem), InputError);

  AnalyticProblem r;
  r.problem.initial_views.clear();
  EXPECT_THROW(t.setup(r.problem), InputError);
}

TEST(ViewSchedulerOptions, DefaultsRoundTripAndBadValuesAreRejected) {
  ParameterSchema schema;
  add_view_scheduler_parameters(schema);
  const ViewSchedulerOptions o = view_scheduler_options(default_parameters(schema, "optimizer 'test'"));
  const ViewSchedulerOptions d;
  EXPECT_EQ(o.convergence_window, d.convergence_window);
  EXPECT_EQ(o.convergence_threshold, d.convergence_threshold);
  EXPECT_EQ(o.target_fraction, d.target_fraction);
  EXPECT_EQ(o.adapt_view_count, d.adapt_view_count);
  EXPECT_EQ(o.reevaluated_orientation, ReevaluatedOrientation::Auto);
  EXPECT_EQ(o.independence, Independence::Auto);

  ConfigNode node = ConfigNode::map(SourceLocation{"x.yaml", 1, 1});
  node.set("boundary_penalty", ConfigNode::scalar("2", SourceLocation{"x.yaml", 4, 21}));
  EXPECT_THROW(bind_parameters(schema, node, "optimizer 'test'"), ConfigError);

  ViewSchedulerOptions bad;
  bad.convergence_window = 0;
  EXPECT_THROW(bad.check(), ConfigError);
}

}  // namespace
}  // namespace reconplan
