#include "reconplan/cli/common.h"

#include <spdlog/spdlog.h>

namespace reconplan::cli {

void add_config_options(CLI::App& command, ConfigOptions& options) {
  command.add_option("-c,--config", options.config_file,
                     "Config file (YAML); without it the embedded default (configs/default.yaml)")
      ->type_name("FILE");
  // allow_extra_args(false): each --set takes exactly one value, so positionals stay positionals.
  command.add_option("--set", options.overrides,
                     "Override a config value, e.g. --set optimizer.max_iterations=100 (repeatable; value is YAML)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  command.add_option("--plugin-path", options.plugin_paths,
                     "Also search this directory (or library file) for plugins, before all others (repeatable)")
      ->type_name("DIR")
      ->allow_extra_args(false);
}

ConfigNode load_config_from_options(const ConfigOptions& options) {
  return options.config_file.empty() ? default_config(options.overrides)
                                     : load_config(options.config_file, options.overrides);
}

std::string describe_config_origin(const ConfigOptions& options) {
  std::string origin = options.config_file.empty() ? "embedded default config" : options.config_file;
  for (const auto& set : options.overrides) origin += " --set " + set;
  return origin;
}

std::vector<std::filesystem::path> plugin_search_paths(const ConfigOptions& options, const ConfigNode& config) {
  std::vector<std::filesystem::path> paths(options.plugin_paths.begin(), options.plugin_paths.end());
  for (auto& p : reconplan::plugin_search_paths(config)) paths.push_back(std::move(p));
  return paths;
}

PluginRegistry discover_plugins(const ConfigOptions& options, const ConfigNode& config) {
  PluginRegistry registry = PluginRegistry::discover(plugin_search_paths(options, config));
  for (const auto& problem : registry.problems()) spdlog::warn("plugin discovery: {}", problem);
  spdlog::debug("plugins: {} found", registry.plugins().size());
  return registry;
}

}  // namespace reconplan::cli
