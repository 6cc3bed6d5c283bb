// The simplex plugin through the plugin registry: sizes that contradict each other are a config
// error at the key (the search core is core/reconplan/optimize/simplex_search, tested in tests/optimize).
#include <string>

#include <gtest/gtest.h>

#include "reconplan/config/config_node.h"
#include "reconplan/optimize/optimizer.h"
#include "reconplan/util/error.h"
#include "optimize/plugin_registry_fixture.h"

namespace reconplan {
namespace {

using test::registry;
using test::section;

TEST(SimplexPlugin, InconsistentSizesAreAConfigErrorAtTheKey) {
  if (!registry().find(PluginKind::Optimizer, "simplex")) GTEST_SKIP() << "simplex plugin not built";
  const PluginInfo& info = registry().get(PluginKind::Optimizer, "simplex");
  const ParameterSet params =
      bind_parameters(info.schema, section({{"simplex_size_fraction", "0.01"}, {"min_size_fraction", "0.05"}}),
                      "optimizer 'simplex'");
  try {
    registry().create<Optimizer>("simplex", params);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test.yaml:3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace reconplan
