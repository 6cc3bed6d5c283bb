#pragma once
// Options and helpers shared by the subcommands that read a config (plan, evaluate, plugins, ...):
//   -c/--config FILE        the config (its `base:` chain; without -c the embedded default)
//   --set key.path=value    repeatable override, value parsed as YAML (`--set optimizer=nelder_mead`)
//   --plugin-path DIR       repeatable, searched before the config's plugins.paths
//
// Usage inside a command's setup (the options must outlive parsing, hence the shared_ptr):
//   auto options = std::make_shared<ConfigOptions>();
//   add_config_options(sub, *options);
//   return [options] { const ConfigNode config = load_config_from_options(*options); ... };
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "reconplan/config/config_node.h"
#include "reconplan/plugin/plugin_registry.h"

namespace reconplan::cli {

struct ConfigOptions {
  std::string config_file;                 ///< empty: the embedded default config
  std::vector<std::string> overrides;      ///< "a.b.c=value", in command-line order
  std::vector<std::string> plugin_paths;   ///< --plugin-path, searched first
};

/// Adds -c/--config, --set and --plugin-path to `command`.
void add_config_options(CLI::App& command, ConfigOptions& options);

/// The fully resolved config: the file with its bases (or the embedded default), then --set.
ConfigNode load_config_from_options(const ConfigOptions& options);

/// One line for logs and the resolved config's header, e.g. "configs/x.yaml --set seed=2".
std::string describe_config_origin(const ConfigOptions& options);

/// The extra plugin search paths of a command: --plugin-path, then the config's plugins.paths.
std::vector<std::filesystem::path> plugin_search_paths(const ConfigOptions& options, const ConfigNode& config);

/// Plugin discovery for a command: --plugin-path, then the config's plugins.paths, then
/// RECONPLAN_PLUGIN_PATH and the build/install tree. Logs the problems found as warnings.
PluginRegistry discover_plugins(const ConfigOptions& options, const ConfigNode& config);

}  // namespace reconplan::cli
