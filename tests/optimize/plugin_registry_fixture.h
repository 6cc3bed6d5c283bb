#pragma once
// The plugin registry of the build tree and a config section with file positions, for the tests
// that drive optimizer plugins through the registry (tests/optimize and plugins/optimizers/*).
#include <initializer_list>
#include <utility>

#include "reconplan/config/config_node.h"
#include "reconplan/plugin/plugin_registry.h"

namespace reconplan::test {

/// Discovered once per test program (ctest clears RECONPLAN_PLUGIN_PATH: the build tree's plugins).
inline const PluginRegistry& registry() {
  static const PluginRegistry r = PluginRegistry::discover();
  return r;
}

/// A section of scalars as a YAML file gives it: test.yaml, one entry a line from line 2, column 3.
inline ConfigNode section(std::initializer_list<std::pair<const char*, const char*>> entries) {
  ConfigNode node = ConfigNode::map(SourceLocation{"test.yaml", 1, 1});
  int line = 2;
  for (const auto& [key, value] : entries) {
    node.set(key, ConfigNode::scalar(value, SourceLocation{"test.yaml", line++, 3}));
  }
  return node;
}

}  // namespace reconplan::test
