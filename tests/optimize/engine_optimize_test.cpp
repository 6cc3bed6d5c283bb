// The optimizers on the real engine: the cpu backend and the smith2018 heuristic, loaded through
// the plugin registry, on the tight block at a low sample density.
#include <gtest/gtest.h>

#include "reconplan/airspace/min_distance_airspace.h"
#include "reconplan/config/config_node.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/plugin/plugin_registry.h"
#include "plugin_registry_fixture.h"
#include "scheduler_fixture.h"
#include "tight_scene.h"

namespace reconplan {
namespace {

using test::registry;

struct EngineRun {
  OptimizationResult result;
  double initial_objective = 0.0;
  double final_objective = 0.0;
  bool all_safe = true;
};

EngineRun run_engine(const std::string& optimizer_name, int threads, std::uint64_t seed) {
  const TriangleMesh mesh = test::tight_block();
  const SampleSet samples = sample_surface(mesh, 0.5, 1);
  const MinDistanceAirspace airspace(mesh, MinDistanceAirspaceOptions{});

  ConfigNode heuristic_node = ConfigNode::map(SourceLocation{"test", 1, 1});
  heuristic_node.set("max_distance_m", ConfigNode::scalar("40", SourceLocation{"test", 2, 1}));
  const auto& hinfo = registry().get(PluginKind::Heuristic, "smith2018");
  std::shared_ptr<Heuristic> heuristic =
      registry().create<Heuristic>("smith2018", bind_parameters(hinfo.schema, heuristic_node, "heuristic"));
  EngineScene scene;
  scene.proxy = &mesh;
  scene.samples = &samples;
  heuristic->setup(scene.camera);
  scene.heuristic = heuristic;
  scene.options.threads = threads;
  const auto& binfo = registry().get(PluginKind::Backend, "cpu");
  auto backend = registry().create<Backend>("cpu", default_parameters(binfo.schema, "backend"));
  backend->setup(scene);

  OptimizationProblem problem;
  problem.backend = backend.get();
  problem.airspace = &airspace;
  problem.camera = scene.camera;
  problem.max_view_distance_m = heuristic->max_distance_m();
  problem.samples = &samples;
  problem.seed = seed;
  problem.threads = threads;
  for (double y : {15.0, 45.0})
    for (double x : {15.0, 45.0}) {
      ViewPose v;
      v.position = Vec3d(x, y, 30.0);
      problem.initial_views.push_back(v);
    }

  ConfigNode node = ConfigNode::map(SourceLocation{"test", 1, 1});
  node.set("max_iterations", ConfigNode::scalar("24", SourceLocation{"test", 2, 1}));
  node.set("convergence_threshold", ConfigNode::scalar("0", SourceLocation{"test", 3, 1}));
  const auto& oinfo = registry().get(PluginKind::Optimizer, optimizer_name);
  auto optimizer = registry().create<Optimizer>(optimizer_name, bind_parameters(oinfo.schema, node, "optimizer"));
  EngineRun run;
  optimizer->setup(problem);
  run.initial_objective = backend->objective();
  run.result = optimizer->solve(Termination());
  run.final_objective = backend->objective();
  for (const ViewPose& v : run.result.views) run.all_safe = run.all_safe && airspace.is_safe(v.position);
  return run;
}

class EngineOptimize : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    for (auto [kind, name] : {std::pair{PluginKind::Backend, "cpu"}, std::pair{PluginKind::Heuristic, "smith2018"},
                              std::pair{PluginKind::Optimizer, GetParam().c_str()}}) {
      if (!registry().find(kind, name)) GTEST_SKIP() << plugin_kind_name(kind) << " plugin '" << name << "' not built";
    }
  }
};

TEST_P(EngineOptimize, LowersTheObjectiveSafelyAndIgnoresTheThreadCount) {
  const EngineRun one = run_engine(GetParam(), 1, 3);
  EXPECT_LT(one.final_objective, one.initial_objective);
  EXPECT_TRUE(one.all_safe);
  EXPECT_EQ(one.result.views.size(), 4u);
  const EngineRun two = run_engine(GetParam(), 2, 3);
  EXPECT_TRUE(test::same_views(one.result.views, two.result.views)) << "1 and 2 threads differ";
  EXPECT_DOUBLE_EQ(one.final_objective, two.final_objective);
}

INSTANTIATE_TEST_SUITE_P(Plugins, EngineOptimize, ::testing::Values("simplex", "nlopt"));

}  // namespace
}  // namespace reconplan
