// Conformance of every plugin in the build tree: discovered without problems, a sane schema
// (documented, defaults within their own ranges), constructible with its defaults, rejecting an
// unknown parameter with its location, and binding its own defaults written back as YAML.
// The suite requires at least one plugin of each kind: a tree without them is not a working
// reconplan, so the test fails rather than passing vacuously.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "reconplan/engine/backend.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/optimize/optimizer.h"
#include "reconplan/plugin/plugin_registry.h"
#include "reconplan/tour/tour_solver.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;

const PluginRegistry& registry() {
  static const PluginRegistry instance = PluginRegistry::discover();
  return instance;
}

std::vector<std::string> built_plugin_targets() {
  std::vector<std::string> targets;
  std::stringstream in(RECONPLAN_BUILT_PLUGINS);
  std::string target;
  while (std::getline(in, target, ',')) {
    if (!target.empty()) targets.push_back(target);
  }
  return targets;
}

std::string problems_text() {
  std::string text;
  for (const auto& p : registry().problems()) text += "\n  " + p;
  return text;
}

TEST(PluginTree, EveryKindHasAPlugin) {
  for (PluginKind kind : {PluginKind::Heuristic, PluginKind::Backend, PluginKind::Optimizer, PluginKind::Tour}) {
    EXPECT_FALSE(registry().names(kind).empty())
        << "no " << plugin_kind_name(kind) << " plugin found in the build tree" << problems_text();
  }
}

TEST(PluginTree, EveryBuiltPluginIsDiscoveredWithoutProblems) {
  EXPECT_TRUE(registry().problems().empty()) << "problems:" << problems_text();
  for (const auto& target : built_plugin_targets()) {
    const fs::path file = fs::path(RECONPLAN_BUILD_PLUGIN_DIR) / (target + ".so");
    const bool found = std::any_of(registry().plugins().begin(), registry().plugins().end(),
                                   [&](const PluginInfo& info) { return fs::equivalent(info.library, file); });
    EXPECT_TRUE(found) << target << " was built but not discovered as " << file << problems_text();
  }
  EXPECT_EQ(registry().plugins().size(), built_plugin_targets().size());
}

// Shipped configs are validated in full (core sections, plugin sections, `backend: auto`,
// `optimizer: none`) by tests/configs.

// One plugin per test instance, so that failures name the plugin.
class PluginConformance : public ::testing::TestWithParam<std::size_t> {
 protected:
  const PluginInfo& info() const { return registry().plugins().at(GetParam()); }
  std::string owner() const { return std::string(plugin_kind_name(info().kind)) + " '" + info().name + "'"; }
};

bool is_snake_case(const std::string& name) {
  return !name.empty() && std::islower(static_cast<unsigned char>(name.front())) &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
         });
}

TEST_P(PluginConformance, ManifestAndSchemaAreWellFormed) {
  EXPECT_FALSE(info().summary.empty()) << owner() << ": one-line summary missing";
  EXPECT_EQ(info().library.filename().string(),
            std::string("reconplan_") + plugin_kind_name(info().kind) + "_" + info().name + ".so");
  for (const ParamSpec& spec : info().schema.specs()) {
    SCOPED_TRACE(owner() + " parameter '" + spec.name + "'");
    EXPECT_TRUE(is_snake_case(spec.name)) << "parameter names are snake_case";
    EXPECT_FALSE(spec.doc.empty()) << "every parameter needs a one-line doc (ParamSpec::describe)";
    if (spec.min_value && spec.max_value) {
      EXPECT_LE(*spec.min_value, *spec.max_value);
    }
    if (!spec.choices.empty()) {
      EXPECT_EQ(spec.type, reconplan::ParamType::String) << "choices are for strings";
    }
    EXPECT_TRUE(spec.default_value.has_value()) << "a plugin must construct with defaults alone";
  }
}

TEST_P(PluginConformance, DefaultsWrittenAsYamlBindToThemselves) {
  // Every default written out explicitly (as a user would copy it from `reconplan plugins NAME`)
  // must pass the plugin's own range and choice checks and bind to the same values.
  ConfigNode section = ConfigNode::map(SourceLocation{"conformance.yaml", 1, 1});
  section.set("plugin", ConfigNode::scalar(info().name, SourceLocation{"conformance.yaml", 1, 9}));
  int line = 2;
  for (const ParamSpec& spec : info().schema.specs()) {
    if (!spec.default_value) continue;
    const SourceLocation where{"conformance.yaml", line++, 3};
    if (const auto* list = std::get_if<std::vector<double>>(&*spec.default_value)) {
      std::vector<ConfigNode> items;
      for (double v : *list) items.push_back(ConfigNode::scalar(param_value_text(ParamValue{v}), where));
      section.set(spec.name, ConfigNode::sequence(std::move(items), where));
    } else if (spec.type == reconplan::ParamType::String) {
      section.set(spec.name, ConfigNode::quoted_scalar(param_value_text(*spec.default_value), where));
    } else {
      section.set(spec.name, ConfigNode::scalar(param_value_text(*spec.default_value), where));
    }
  }
  const auto [name, explicit_params] = registry().bind_section(info().kind, section, plugin_kind_name(info().kind));
  EXPECT_EQ(name, info().name);
  EXPECT_EQ(explicit_params.to_json(), default_parameters(info().schema, owner()).to_json());
}

TEST_P(PluginConformance, RejectsAnUnknownParameterWithItsLocation) {
  const ConfigNode root = parse_yaml_string(std::string("section:\n  plugin: ") + info().name +
                                                "\n  no_such_parameter_xyz: 1\n",
                                            "conformance.yaml");
  try {
    registry().bind_section(info().kind, root.at("section"), plugin_kind_name(info().kind));
    FAIL() << owner() << " accepted an unknown parameter";
  } catch (const ConfigError& e) {
    const std::string expected = "conformance.yaml:3:3: " + owner() + ": unknown parameter 'no_such_parameter_xyz' (";
    EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u) << e.what();
  }
}

template <class Interface>
void construct_with_defaults(const PluginInfo& info) {
  const ConfigNode shorthand = ConfigNode::scalar(info.name, SourceLocation{"conformance.yaml", 1, 1});
  const std::shared_ptr<Interface> object =
      registry().create_from_config<Interface>(shorthand, plugin_kind_name(info.kind));
  EXPECT_NE(object, nullptr);
}

TEST_P(PluginConformance, ConstructsWithItsDefaults) {
  try {
    switch (info().kind) {
      case PluginKind::Heuristic: construct_with_defaults<Heuristic>(info()); break;
      case PluginKind::Backend: construct_with_defaults<Backend>(info()); break;
      case PluginKind::Optimizer: construct_with_defaults<Optimizer>(info()); break;
      case PluginKind::Tour: construct_with_defaults<TourSolver>(info()); break;
    }
  } catch (const DeviceError& e) {
    GTEST_SKIP() << owner() << " needs a device that this machine lacks: " << e.what();
  }
}

std::string instance_name(const ::testing::TestParamInfo<std::size_t>& param) {
  const PluginInfo& info = registry().plugins().at(param.param);
  return std::string(plugin_kind_name(info.kind)) + "_" + info.name;
}

std::vector<std::size_t> all_plugins() {
  std::vector<std::size_t> indices(registry().plugins().size());
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = i;
  return indices;
}

INSTANTIATE_TEST_SUITE_P(Discovered, PluginConformance, ::testing::ValuesIn(all_plugins()), instance_name);
// With no plugins at all, PluginTree.EveryKindHasAPlugin fails; the empty suite is then expected.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(PluginConformance);

}  // namespace
}  // namespace reconplan
