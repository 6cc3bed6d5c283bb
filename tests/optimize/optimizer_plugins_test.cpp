// Conformance of the optimizer plugins (as OMPL's planner conformance test): loaded through the
// registry, defaults bind, unknown parameters are rejected, results are safe and repeatable.
// What is specific to one plugin is tested in its folder (plugins/optimizers/<name>/).
#include <gtest/gtest.h>

#include "reconplan/config/config_node.h"
#include "reconplan/plugin/plugin_registry.h"
#include "reconplan/util/error.h"
#include "plugin_registry_fixture.h"
#include "scheduler_fixture.h"

namespace reconplan {
namespace {

using test::registry;
using test::section;

class OptimizerConformance : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!registry().find(PluginKind::Optimizer, GetParam())) {
      GTEST_SKIP() << "optimizer plugin '" << GetParam() << "' not built (searched the build tree)";
    }
  }
  std::shared_ptr<Optimizer> create(const ConfigNode& node) const {
    const PluginInfo& info = registry().get(PluginKind::Optimizer, GetParam());
    const ParameterSet params = bind_parameters(info.schema, node, "optimizer '" + GetParam() + "'");
    return registry().create<Optimizer>(GetParam(), params);
  }
};

TEST_P(OptimizerConformance, DefaultsBindAndEveryParameterIsDocumented) {
  const PluginInfo& info = registry().get(PluginKind::Optimizer, GetParam());
  EXPECT_NO_THROW(default_parameters(info.schema, "optimizer"));
  for (const ParamSpec& spec : info.schema.specs()) EXPECT_FALSE(spec.doc.empty()) << spec.name;
  for (const char* shared : {"max_iterations", "max_time_s", "convergence_window", "convergence_threshold",
                             "adapt_view_count", "target_fraction", "max_views"}) {
    EXPECT_NE(info.schema.find(shared), nullptr) << shared;
  }
}

TEST_P(OptimizerConformance, UnknownParametersAreRejectedWithASuggestion) {
  try {
    create(section({{"max_iteration", "5"}}));
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("max_iteration"), std::string::npos) << what;
    EXPECT_NE(what.find("max_iterations"), std::string::npos) << what;
    EXPECT_NE(what.find("test.yaml:2"), std::string::npos) << what;
  }
}

TEST_P(OptimizerConformance, ImprovesStaysSafeAndRepeats) {
  auto optimizer = create(section({{"max_iterations", "60"}, {"convergence_threshold", "0"}}));
  test::AnalyticProblem p(5);
  optimizer->setup(p.problem);
  const double initial = p.backend->objective();
  const OptimizationResult first = optimizer->solve(Termination());
  EXPECT_EQ(first.views.size(), p.problem.initial_views.size());
  EXPECT_GE(first.iterations, 60u);
  EXPECT_EQ(first.termination_reason, "max_iterations");
  EXPECT_GT(first.candidate_evaluations, 60u);
  EXPECT_LT(p.backend->objective(), initial);
  ASSERT_FALSE(first.history.empty());
  EXPECT_NEAR(first.history.front().objective, initial, 1e-9 * initial);
  for (const ViewPose& v : first.views) EXPECT_TRUE(p.airspace->is_safe(v.position));

  // setup() again on the same problem starts over: the same result.
  test::AnalyticProblem q(5);
  optimizer->setup(q.problem);
  const OptimizationResult second = optimizer->solve(Termination());
  EXPECT_TRUE(test::same_views(first.views, second.views));
  optimizer->clear();
}

INSTANTIATE_TEST_SUITE_P(Plugins, OptimizerConformance, ::testing::Values("simplex", "nlopt"));

}  // namespace
}  // namespace reconplan
