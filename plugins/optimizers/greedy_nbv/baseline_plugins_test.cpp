// The baseline "optimizers" through the plugin registry on a tiny scene with the real cpu engine:
// they place the expected number of views, all inside the airspace, and report like optimizers.
#include <gtest/gtest.h>

#include "optimize/plugin_registry_fixture.h"
#include "reconplan/airspace/min_distance_airspace.h"
#include "reconplan/config/config_node.h"
#include "reconplan/optimize/optimizer.h"
#include "reconplan/planning/engine_session.h"
#include "reconplan/planning/initial_views.h"
#include "reconplan/plugin/plugin_registry.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

using test::registry;
using test::section;

/// Two blocks on a 60 × 60 m ground plane, sampled sparsely, with a nadir grid as the initial network.
class Baselines : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"nadir_grid", "oblique_grid", "greedy_nbv"}) {
      if (!registry().find(PluginKind::Optimizer, name)) GTEST_SKIP() << "optimizer plugin " << name << " not built";
    }
    if (!registry().find(PluginKind::Backend, "cpu") || !registry().find(PluginKind::Heuristic, "smith2018")) {
      GTEST_SKIP() << "the cpu backend and smith2018 plugins are not built";
    }
    TriangleMesh mesh;
    mesh.vertices = {{-30, -30, 0}, {30, -30, 0}, {30, 30, 0}, {-30, 30, 0}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    append_block(mesh, {-15, -10}, {-5, 5}, 12);
    append_block(mesh, {5, -5}, {15, 10}, 8);
    const ConfigNode root = default_config({"sampling.density_per_m2=0.5", "heuristic.max_distance_m=40",
                                            "engine.histogram_subdivisions=1", "engine.orientation_resolution_deg=10"});
    session_ = make_engine_session(mesh, camera_, root, registry());
    airspace_ = std::make_unique<MinDistanceAirspace>(mesh, MinDistanceAirspaceOptions{});
    NadirGridOptions grid;
    grid.altitude_m = 30;
    grid.forward_overlap = grid.side_overlap = 0.6;
    problem_.initial_views = nadir_grid(session_->area(), camera_, grid, airspace_.get()).views;
    ASSERT_GT(problem_.initial_views.size(), 4u);
    problem_.backend = session_->backend.get();
    problem_.airspace = airspace_.get();
    problem_.camera = camera_;
    problem_.max_view_distance_m = session_->max_distance_m();
    problem_.scene_bounds = bounding_box(mesh).cast<double>();
    problem_.samples = &session_->samples;
    session_->backend->set_views(problem_.initial_views);
  }

  static void append_block(TriangleMesh& mesh, Vec2d lo, Vec2d hi, float height) {
    const auto base = static_cast<int>(mesh.vertices.size());
    for (int i = 0; i < 8; ++i) {
      mesh.vertices.emplace_back(static_cast<float>(i & 1 ? hi.x() : lo.x()), static_cast<float>(i & 2 ? hi.y() : lo.y()),
                                 i & 4 ? height : 0.0f);
    }
    const int quads[5][4] = {{4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
      mesh.triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
      mesh.triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
    }
  }

  OptimizationResult run(const char* name, const ConfigNode& params) {
    const PluginInfo& info = registry().get(PluginKind::Optimizer, name);
    auto optimizer = registry().create<Optimizer>(name, bind_parameters(info.schema, params, std::string("optimizer '") + name + "'"));
    optimizer->setup(problem_);
    OptimizationResult result = optimizer->solve(Termination());
    for (const ViewPose& v : result.views) EXPECT_TRUE(airspace_->is_safe(v.position)) << name;
    EXPECT_EQ(session_->backend->figures().num_active_views, result.views.size()) << name;
    EXPECT_FALSE(result.history.empty()) << name;
    if (!result.history.empty()) {
      EXPECT_NEAR(result.history.back().objective, session_->backend->objective(), 1e-6);
    }
    return result;
  }

  Camera camera_;
  std::unique_ptr<EngineSession> session_;
  std::unique_ptr<MinDistanceAirspace> airspace_;
  OptimizationProblem problem_;
};

TEST_F(Baselines, NadirGridPlacesTheGridOfItsParameters) {
  const OptimizationResult r = run("nadir_grid", section({{"altitude_m", "30"}, {"forward_overlap", "0.6"}, {"side_overlap", "0.6"}}));
  // The same parameters as the initial network: the same views.
  ASSERT_EQ(r.views.size(), problem_.initial_views.size());
  for (std::size_t i = 0; i < r.views.size(); ++i) {
    EXPECT_LT((r.views[i].position - problem_.initial_views[i].position).norm(), 1e-9);
    EXPECT_EQ(r.views[i].pitch_deg, -90.0);
  }
  EXPECT_EQ(r.termination_reason, "placed");
  // Denser overlaps: more views.
  EXPECT_GT(run("nadir_grid", section({{"altitude_m", "30"}})).views.size(), r.views.size());
}

TEST_F(Baselines, ObliqueGridMatchesTheInitialCountByDefault) {
  const OptimizationResult r = run("oblique_grid", section({{"altitude_m", "30"}}));
  EXPECT_EQ(r.views.size(), problem_.initial_views.size());
  std::size_t oblique = 0;
  for (const ViewPose& v : r.views) oblique += std::abs(v.pitch_deg + 45.0) < 1e-9;
  EXPECT_GE(oblique, r.views.size() / 2);  // 80 % at 45°, a few may be moved by the airspace
  EXPECT_EQ(run("oblique_grid", section({{"count", "25"}, {"altitude_m", "30"}})).views.size(), 25u);
}

TEST_F(Baselines, GreedyNextBestViewSpendsTheBudgetAndLowersTheObjectiveEveryPick) {
  const OptimizationResult r =
      run("greedy_nbv", section({{"count", "6"}, {"max_candidates", "120"}, {"lazy_batch", "16"}, {"refresh_interval", "3"}}));
  ASSERT_EQ(r.views.size(), 6u);
  EXPECT_EQ(r.termination_reason, "view_budget");
  ASSERT_EQ(r.history.size(), 6u);
  for (std::size_t i = 1; i < r.history.size(); ++i) EXPECT_LT(r.history[i].objective, r.history[i - 1].objective);
  // Full evaluations at picks 0 and 3, lazy ones (16 candidates) at the others.
  const std::size_t candidates = r.details["candidates"].get<std::size_t>();
  EXPECT_EQ(r.candidate_evaluations, 2 * candidates + 4 * 16);
  // Deterministic: the same problem gives the same views.
  session_->backend->set_views(problem_.initial_views);
  const OptimizationResult again =
      run("greedy_nbv", section({{"count", "6"}, {"max_candidates", "120"}, {"lazy_batch", "16"}, {"refresh_interval", "3"}}));
  for (std::size_t i = 0; i < r.views.size(); ++i) EXPECT_EQ(r.views[i].position, again.views[i].position);
}

TEST_F(Baselines, BadParametersAreRejected) {
  const PluginInfo& info = registry().get(PluginKind::Optimizer, "oblique_grid");
  EXPECT_THROW(bind_parameters(info.schema, section({{"cuont", "3"}}), "optimizer 'oblique_grid'"), ConfigError);
  EXPECT_THROW(bind_parameters(info.schema, section({{"altitude_m", "-1"}}), "optimizer 'oblique_grid'"), ConfigError);
}

}  // namespace
}  // namespace reconplan
