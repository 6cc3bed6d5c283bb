// `reconplan plugins`: every plugin found (kind, name, summary, library) and the problems met on
// the way; `reconplan plugins NAME` prints the parameter table of one plugin, with its defaults.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>

#include "reconplan/cli/command.h"
#include "reconplan/cli/common.h"
#include "reconplan/util/error.h"

namespace reconplan::cli {
namespace {

struct PluginsOptions {
  ConfigOptions config;
  std::string name;
  std::string kind;
};

// Prints rows as left-aligned columns separated by two spaces; the last column is not padded.
void print_table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> widths;
  for (const auto& row : rows) {
    widths.resize(std::max(widths.size(), row.size()), 0);
    for (std::size_t i = 0; i < row.size(); ++i) widths[i] = std::max(widths[i], row[i].size());
  }
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t i = 0; i < row.size(); ++i) {
      line += row[i];
      if (i + 1 < row.size()) line += std::string(widths[i] - row[i].size() + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    std::printf("%s\n", line.c_str());
  }
}

void print_search_summary(const PluginRegistry& registry) {
  std::printf("\nsearched:\n");
  for (const auto& dir : registry.searched()) std::printf("  %s\n", dir.string().c_str());
  if (!registry.problems().empty()) {
    std::printf("\nproblems (%zu):\n", registry.problems().size());
    for (const auto& problem : registry.problems()) std::printf("  %s\n", problem.c_str());
  }
}

int list_plugins(const PluginRegistry& registry) {
  if (registry.plugins().empty()) {
    std::printf("no plugins found\n");
    print_search_summary(registry);
    std::printf("\nbuild the plugins, or point --plugin-path or RECONPLAN_PLUGIN_PATH at their directory\n");
    return 1;
  }
  std::vector<std::vector<std::string>> rows{{"KIND", "NAME", "SUMMARY"}};
  for (const auto& info : registry.plugins()) rows.push_back({plugin_kind_name(info.kind), info.name, info.summary});
  print_table(rows);
  std::printf("\nlibraries:\n");
  for (const auto& info : registry.plugins()) {
    std::printf("  %-9s %-16s %s\n", plugin_kind_name(info.kind), info.name.c_str(), info.library.string().c_str());
  }
  print_search_summary(registry);
  std::printf("\n`reconplan plugins NAME` shows a plugin's parameters\n");
  return 0;
}

void print_parameters(const PluginInfo& info) {
  std::printf("%s '%s': %s\nlibrary: %s\n\n", plugin_kind_name(info.kind), info.name.c_str(), info.summary.c_str(),
              info.library.string().c_str());
  if (info.schema.specs().empty()) {
    std::printf("no parameters\n");
    return;
  }
  std::vector<std::vector<std::string>> rows{{"PARAMETER", "TYPE", "DEFAULT", "ALLOWED", "UNIT", "DESCRIPTION"}};
  for (const auto& spec : info.schema.specs()) {
    rows.push_back({spec.name, param_type_name(spec.type),
                    spec.default_value ? param_value_text(*spec.default_value) : "(required)",
                    param_constraint_text(spec), spec.unit, spec.doc});
  }
  print_table(rows);
  std::printf("\nin a config:\n  %s:\n    plugin: %s\n    %s: %s\n", plugin_kind_name(info.kind), info.name.c_str(),
              info.schema.specs().front().name.c_str(),
              info.schema.specs().front().default_value
                  ? param_value_text(*info.schema.specs().front().default_value).c_str()
                  : "...");
}

int show_plugin(const PluginRegistry& registry, const std::string& name, const std::optional<PluginKind>& kind) {
  std::vector<const PluginInfo*> matches;
  std::vector<std::string> all_names;
  for (const auto& info : registry.plugins()) {
    if (kind && info.kind != *kind) continue;
    all_names.push_back(info.name);
    if (info.name == name) matches.push_back(&info);
  }
  if (matches.empty()) {
    std::string searched;
    for (const auto& dir : registry.searched()) searched += (searched.empty() ? "" : ", ") + dir.string();
    const std::string near = nearest_match(name, all_names);
    std::sort(all_names.begin(), all_names.end());
    std::string available;
    for (const auto& n : all_names) available += (available.empty() ? "" : ", ") + n;
    throw PluginError("unknown plugin '" + name + "' (" + (near.empty() ? "" : "did you mean '" + near + "'? ") +
                      (available.empty() ? "no plugins were found" : "available: " + available) +
                      "; searched: " + (searched.empty() ? "nothing" : searched) + ")");
  }
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (i) std::printf("\n");
    print_parameters(*matches[i]);
  }
  return 0;
}

int run_plugins(const PluginsOptions& options) {
  const std::optional<PluginKind> kind =
      options.kind.empty() ? std::nullopt : std::optional<PluginKind>(plugin_kind_from_name(options.kind));
  const ConfigNode config = load_config_from_options(options.config);
  // Not discover_plugins(): the problems are part of this command's output, not warnings.
  const PluginRegistry registry = PluginRegistry::discover(plugin_search_paths(options.config, config));
  return options.name.empty() ? list_plugins(registry) : show_plugin(registry, options.name, kind);
}

const CommandRegistration registration(
    "plugins", "List the plugins found (kind, name, library, summary) or show one plugin's parameters", 20,
    [](CLI::App& app) -> std::function<int()> {
      auto options = std::make_shared<PluginsOptions>();
      app.add_option("name", options->name, "Plugin to describe (its parameter table with defaults)");
      app.add_option("--kind", options->kind, "Only plugins of this kind (heuristic, backend, optimizer, tour)");
      add_config_options(app, options->config);
      return [options] { return run_plugins(*options); };
    });

}  // namespace
}  // namespace reconplan::cli
