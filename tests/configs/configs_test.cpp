// Every shipped config loads and validates; typical mistakes in a plan config are reported with
// their location before any work starts.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "reconplan/config/config_node.h"
#include "reconplan/pipeline/plan_config.h"
#include "reconplan/plugin/plugin_registry.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

const PluginRegistry& registry() {
  static const PluginRegistry r = PluginRegistry::discover();
  return r;
}

TEST(ShippedConfigs, EveryConfigLoadsAndValidates) {
  const std::filesystem::path dir = std::filesystem::path(RECONPLAN_SOURCE_DIR) / "configs";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const ConfigNode root = load_config(entry.path());
    EXPECT_NO_THROW(validate_plan_config(root, registry()));
    ++count;
  }
  EXPECT_GE(count, 3) << "configs/ should ship the default and example configs";
}

// The paper's reference setting is documented (docs/gpu.md, the config's own comment) as run until
// converged; default.yaml's reproducible 5,000-iteration stop would end it at ~92 % of samples at
// h_max, so the config must lift that limit and keep only a wall-time cap.
TEST(ShippedConfigs, PaperGoth1RunsUntilConverged) {
  const ConfigNode root = load_config(std::filesystem::path(RECONPLAN_SOURCE_DIR) / "configs" / "paper-goth1.yaml");
  const ConfigNode& optimizer = root.at("optimizer");
  EXPECT_EQ(optimizer.at("max_iterations").as_int(), 0);
  EXPECT_GT(optimizer.at("max_time_s").as_double(), 0.0);
}

TEST(ShippedConfigs, EmbeddedDefaultValidates) {
  EXPECT_NO_THROW(validate_plan_config(default_config(), registry()));
}

std::string validation_error(const std::string& yaml, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << yaml;
  try {
    validate_plan_config(load_config(path), registry());
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

TEST(PlanConfigValidation, UnknownSectionNamesNearestAndLocation) {
  const std::string msg = validation_error("seed: 3\noptimiser:\n  plugin: simplex\n", "rp_unknown_section.yaml");
  EXPECT_NE(msg.find("rp_unknown_section.yaml:2:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'optimizer'"), std::string::npos) << msg;
}

TEST(PlanConfigValidation, BadCoreParameterIsLocated) {
  const std::string msg = validation_error("sampling:\n  density_per_m2: -4\n", "rp_bad_density.yaml");
  EXPECT_NE(msg.find("rp_bad_density.yaml:2:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("density_per_m2"), std::string::npos) << msg;
}

TEST(PlanConfigValidation, BadPluginParameterIsLocated) {
  const std::string msg =
      validation_error("heuristic:\n  plugin: smith2018\n  k_1: 30\n", "rp_bad_plugin_param.yaml");
  EXPECT_NE(msg.find("rp_bad_plugin_param.yaml:3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("k1"), std::string::npos) << msg;  // the suggestion
}

TEST(PlanConfigValidation, UnknownPluginListsAlternatives) {
  const std::string msg = validation_error("optimizer: simplx\n", "rp_unknown_plugin.yaml");
  EXPECT_NE(msg.find("simplex"), std::string::npos) << msg;
}

TEST(PlanConfigValidation, DisabledStagesAreAllowed) {
  EXPECT_EQ(validation_error("optimizer: none\ntour: none\n", "rp_disabled.yaml"), "");
}

}  // namespace
}  // namespace reconplan
