// The example heuristic `pair_count` (tests/example_plugins/pair_count: one folder, one
// reconplan_add_plugin call) is found through `plugins.paths`, runs on the cpu backend, and gives
// the figures it implies: h(s) = n(n − 1)/2 for a sample that n views see, and O from those h.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "reconplan/config/config_node.h"
#include "reconplan/engine/objective.h"
#include "reconplan/planning/engine_session.h"
#include "reconplan/plugin/plugin_registry.h"

namespace reconplan {
namespace {

/// A flat 60 × 60 m square of ground, one sample per m².
TriangleMesh ground() {
  TriangleMesh mesh;
  mesh.vertices = {{-30, -30, 0}, {30, -30, 0}, {30, 30, 0}, {-30, 30, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

ViewPose nadir(double x, double y, double z) {
  ViewPose pose;
  pose.position = {x, y, z};
  return pose;
}

ConfigNode config(const std::string& heuristic) {
  return default_config({"plugins.paths=" RECONPLAN_EXAMPLE_PLUGIN_DIR, "heuristic.plugin=" + heuristic,
                         "heuristic.max_distance_m=50", "backend.plugin=cpu", "sampling.density_per_m2=1",
                         "engine.h_max=3", "engine.lambda=1"});
}

class ExampleHeuristic : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_ = PluginRegistry::discover(plugin_search_paths(config("pair_count")));
    if (!registry_.find(PluginKind::Backend, "cpu")) GTEST_SKIP() << "the cpu backend plugin is not built";
    ASSERT_TRUE(registry_.find(PluginKind::Heuristic, "pair_count"))
        << "pair_count not found in " << RECONPLAN_EXAMPLE_PLUGIN_DIR;
  }

  std::unique_ptr<EngineSession> session(const std::string& heuristic) {
    return make_engine_session(ground(), camera_preset("sony-nex7"), config(heuristic), registry_);
  }

  PluginRegistry registry_;
};

TEST_F(ExampleHeuristic, IsFoundOnlyThroughPluginsPaths) {
  // Built outside the plugin directory: the normal search (no plugins.paths) does not see it.
  const PluginRegistry plain = PluginRegistry::discover();
  EXPECT_FALSE(plain.find(PluginKind::Heuristic, "pair_count"));
  EXPECT_TRUE(plain.find(PluginKind::Heuristic, "smith2018"));
}

TEST_F(ExampleHeuristic, CountsThePairsOfViewsThatSeeEachSample) {
  auto s = session("pair_count");
  EXPECT_EQ(s->heuristic_name, "pair_count");
  EXPECT_FALSE(s->heuristic->specs().has_device_code);  // the default specs: a CPU-only heuristic
  // Nadir views at 20 m whose footprints (about 15 × 10 m) overlap partly, and one apart: samples
  // are seen by zero to four views.
  s->backend->set_views(
      std::vector<ViewPose>{nadir(-3, 0, 20), nadir(3, 0, 20), nadir(0, 2, 20), nadir(0, -2, 20), nadir(20, 20, 20)});
  const std::vector<float> h = s->backend->sample_values();
  const std::vector<std::uint32_t> n = s->backend->observation_counts();
  ASSERT_EQ(h.size(), n.size());
  ASSERT_GT(h.size(), 3000u);
  std::set<std::uint32_t> counts(n.begin(), n.end());
  ASSERT_TRUE(counts.count(0) && counts.count(1) && counts.count(2) && counts.count(4))
      << "the views should leave samples seen by 0, 1, 2 and 4 views";
  double expected_objective = 0.0;
  for (std::size_t k = 0; k < h.size(); ++k) {
    ASSERT_EQ(h[k], static_cast<float>(n[k] == 0 ? 0 : n[k] * (n[k] - 1) / 2)) << "sample " << k << " seen " << n[k];
    expected_objective += sample_cost(h[k], n[k], ObjectiveParams{3.0f, 1.0f});
  }
  EXPECT_NEAR(s->backend->objective(), expected_objective, 1e-3 * expected_objective);
  // Where four views overlap h = 6 ≥ h_max: those samples cost nothing.
  const EngineFigures figures = s->backend->figures();
  const auto reached = std::count_if(n.begin(), n.end(), [](std::uint32_t c) { return c >= 3; });
  EXPECT_NEAR(figures.fraction_h_ge_hmax, static_cast<double>(reached) / static_cast<double>(n.size()), 1e-9);
}

TEST_F(ExampleHeuristic, ItsFiguresAreNotSmith2018s) {
  // The same views scored by smith2018 give other values: the plugin named in the config is the
  // one that ran.
  const std::vector<ViewPose> views{nadir(-3, 0, 20), nadir(3, 0, 20), nadir(0, 2, 20)};
  auto counted = session("pair_count");
  auto smith = session("smith2018");
  counted->backend->set_views(views);
  smith->backend->set_views(views);
  const std::vector<float> h_count = counted->backend->sample_values();
  const std::vector<float> h_smith = smith->backend->sample_values();
  ASSERT_EQ(h_count.size(), h_smith.size());
  std::size_t paired = 0, differ = 0;
  for (std::size_t k = 0; k < h_count.size(); ++k) {
    if (h_count[k] == 0.0f) continue;  // seen by fewer than two views: 0 for both
    ++paired;
    differ += std::abs(h_smith[k] - h_count[k]) > 1e-3f;
  }
  ASSERT_GT(paired, 100u);
  EXPECT_EQ(differ, paired);
}

}  // namespace
}  // namespace reconplan
