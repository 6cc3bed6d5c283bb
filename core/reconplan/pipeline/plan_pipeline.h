#pragma once
// `reconplan plan`: the whole pipeline, stage by stage (docs/architecture.md):
//   scene → proxy → airspace → engine (samples, heuristic, backend) → initial views →
//   optimize → tour → trajectory → missions
// Each stage is timed and logged; the output directory gets the resolved config (config.yaml),
// the results of every stage, and summary.json with `version`, `config`, `stages` and `results`.
// A plugin stage that is switched off (`optimizer: none`) is skipped with a log line; the stages
// after it work on what exists (without a tour there is no trajectory and no mission).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/config/config_node.h"

namespace reconplan {

struct PlanRunOptions {
  std::filesystem::path output_dir;           ///< overrides the config's output_dir if not empty
  std::vector<std::filesystem::path> plugin_paths;  ///< searched before the config's plugins.paths
  std::string config_origin;                  ///< where the config came from (for config.yaml)
};

struct PlanOutcome {
  std::filesystem::path output_dir;
  nlohmann::json summary;
};

/// Runs the pipeline. Throws ConfigError / InputError / PluginError / DeviceError / Error.
PlanOutcome run_plan(const ConfigNode& root, const PlanRunOptions& options = {});

}  // namespace reconplan
