// `reconplan parameters`: every config section's and every plugin's parameters (key, type,
// default, allowed values, unit, description) as Markdown, straight from the schemas the code
// binds. docs/parameters.md is this output; the test ParametersDoc.CheckedInFileIsCurrent fails
// when it is stale.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <tuple>

#include "reconplan/cli/command.h"
#include "reconplan/cli/common.h"
#include "reconplan/config/parameter_docs.h"
#include "reconplan/pipeline/config_sections.h"
#include "reconplan/util/error.h"

namespace reconplan::cli {
namespace {

struct ParametersOptions {
  ConfigOptions config;
  std::string output;
};

// "the camera" -> "The camera.": summaries are written as lower-case phrases.
std::string sentence(std::string text) {
  if (!text.empty() && text[0] >= 'a' && text[0] <= 'z') text[0] = static_cast<char>(text[0] - 'a' + 'A');
  return text + ".";
}

std::string parameters_markdown(const PluginRegistry& registry) {
  std::string md =
      "# Parameters\n\n"
      "<!-- Generated from the parameter schemas by `reconplan parameters -o docs/parameters.md`; do not edit. -->\n\n"
      "Every key of a plan configuration (configs/default.yaml shows them in use) with its type, default, allowed "
      "values and unit. A key that is not listed is an error, reported with its file:line:column and the nearest "
      "valid key. `reconplan plugins NAME` shows one plugin's table.\n\n"
      "Top-level keys besides the sections: `seed` (integer >= 0, seeds everything that is random), `output_dir` "
      "(where `reconplan plan` writes), `plugins: {paths: [dir, ...]}` (more plugin directories).\n\n"
      "## Config sections\n";
  for (const ConfigSectionDoc& section : core_config_sections()) {
    md += "\n### `" + section.name + "`\n\n" + sentence(section.summary) + "\n\n" +
          parameter_table_markdown(section.schema);
    if (!section.notes.empty()) md += "\nAlso: " + section.notes + "\n";
  }
  md +=
      "\n## Plugins\n\nThe sections `heuristic`, `backend`, `optimizer` and `tour` name a plugin (`plugin: NAME`, or "
      "just `NAME`) and take its parameters; `backend: auto` picks cuda where a usable GPU exists, else cpu; "
      "`optimizer: none` and `tour: none` skip their stage.\n";
  std::vector<const PluginInfo*> plugins;
  for (const auto& info : registry.plugins()) plugins.push_back(&info);
  std::sort(plugins.begin(), plugins.end(), [](const PluginInfo* a, const PluginInfo* b) {
    return std::tuple(static_cast<int>(a->kind), a->name) < std::tuple(static_cast<int>(b->kind), b->name);
  });
  for (const PluginInfo* info : plugins) {
    md += "\n### " + std::string(plugin_kind_name(info->kind)) + " `" + info->name + "`\n\n" + sentence(info->summary) +
          "\n\n" + parameter_table_markdown(info->schema);
  }
  return md;
}

int run_parameters(const ParametersOptions& options) {
  const ConfigNode config = load_config_from_options(options.config);
  const PluginRegistry registry = discover_plugins(options.config, config);
  if (registry.plugins().empty()) {
    throw PluginError(
        "no plugins found: build them, or point --plugin-path or RECONPLAN_PLUGIN_PATH at their directory");
  }
  const std::string md = parameters_markdown(registry);
  if (options.output.empty()) {
    std::fwrite(md.data(), 1, md.size(), stdout);
    return 0;
  }
  std::ofstream out(options.output, std::ios::binary);
  out << md;
  if (!out.flush()) throw InputError("cannot write " + options.output);
  std::printf("wrote %s (%zu sections, %zu plugins)\n", options.output.c_str(), core_config_sections().size(),
              registry.plugins().size());
  return 0;
}

const CommandRegistration registration(
    "parameters", "Print every config section's and plugin's parameters as Markdown (docs/parameters.md)", 22,
    [](CLI::App& app) -> std::function<int()> {
      auto options = std::make_shared<ParametersOptions>();
      app.add_option("-o,--output", options->output, "Write to this file instead of standard output");
      add_config_options(app, options->config);
      return [options] { return run_parameters(*options); };
    });

}  // namespace
}  // namespace reconplan::cli
