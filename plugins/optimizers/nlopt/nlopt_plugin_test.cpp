// The nlopt plugin through the plugin registry: its parameter schema (the search core is
// tested in nlopt_search_test.cpp).
#include <string>

#include <gtest/gtest.h>

#include "reconplan/config/config_node.h"
#include "reconplan/util/error.h"
#include "optimize/plugin_registry_fixture.h"

namespace reconplan {
namespace {

using test::registry;
using test::section;

TEST(NloptPlugin, UnknownAlgorithmListsTheChoices) {
  if (!registry().find(PluginKind::Optimizer, "nlopt")) GTEST_SKIP() << "nlopt plugin not built";
  const PluginInfo& info = registry().get(PluginKind::Optimizer, "nlopt");
  try {
    bind_parameters(info.schema, section({{"algorithm", "LN_FOO"}}), "optimizer 'nlopt'");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("LN_SBPLX"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace reconplan
