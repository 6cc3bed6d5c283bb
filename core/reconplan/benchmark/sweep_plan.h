#pragma once
// Ablation sweeps (`reconplan sweep`): a grid of config overrides × seeds, each combination one
// `reconplan plan` run. A sweep file (configs/sweeps/*.yaml):
//
//   config: ../ny1.yaml            # optional: the config every run starts from (else the default)
//   set:                           # optional: overrides shared by every run
//     - scene.preset=ny1-like
//     - tour=none
//   axes:                          # the grid: every combination of one value per axis
//     optimizer: [simplex, nlopt, nadir_grid, oblique_grid]
//     initial_views.altitude_m: [20, 30]
//   seeds: [1, 2]                  # optional (default [1]): `seed` of each run
//   parallel: 2                    # optional (default 1): runs at the same time
//
// Relative `config` paths are resolved against the sweep file's directory. Axis values are
// scalars, passed as `--set key=value`.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace reconplan {

struct SweepAxis {
  std::string key;                   ///< config key path, e.g. "optimizer" or "engine.h_max"
  std::vector<std::string> values;
};

struct SweepPlan {
  std::filesystem::path config;      ///< empty: the embedded default
  std::vector<std::string> shared_overrides;
  std::vector<SweepAxis> axes;
  std::vector<std::uint64_t> seeds = {1};
  int parallel = 1;
  std::vector<std::string> plugin_paths;   ///< passed to every run as --plugin-path
};

struct SweepRunSpec {
  std::size_t index = 0;
  std::string name;                              ///< "run_0003"
  std::vector<std::string> axis_values;          ///< one per axis of the plan
  std::uint64_t seed = 1;
  std::vector<std::string> overrides;            ///< shared, then the axes, then seed
};

/// Reads a sweep file. Throws ConfigError with file:line:col for unknown keys or bad values.
SweepPlan read_sweep_plan(const std::filesystem::path& path);
/// An axis from "key=v1,v2,v3" (command line). Throws ConfigError for a malformed text.
SweepAxis parse_sweep_axis(const std::string& text);
/// Every combination (the first axis varies slowest, seeds fastest). Throws ConfigError for a plan
/// without values, duplicate axes or an axis on `seed` (use seeds).
std::vector<SweepRunSpec> expand_sweep(const SweepPlan& plan);

}  // namespace reconplan
