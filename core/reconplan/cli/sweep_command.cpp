// `reconplan sweep`: ablation sweeps — a grid of config overrides × seeds, each combination a
// `reconplan plan` run in a child process (this executable again), one after another or -j N at a
// time, collected into sweep.csv and plotted (objective and fraction h >= h_max against the view
// count, planning time per method) as SVG. The grid comes from a sweep file (format in
// core/reconplan/benchmark/sweep_plan.h, examples in configs/sweeps/) and/or the command line:
//   reconplan sweep configs/sweeps/methods.yaml -j 2 -o out/sweep
//   reconplan sweep --axis optimizer=simplex,nlopt --axis initial_views.altitude_m=20,30
//       --seeds 1,2 --set scene.preset=ny1-like --set tour=none -o out/sweep   (one line)
// Every run's config is loaded and validated before the first run starts.
#include <cstdio>
#include <fstream>
#include <memory>

#include <spdlog/spdlog.h>

#include "reconplan/benchmark/child_process.h"
#include "reconplan/benchmark/sweep_run.h"
#include "reconplan/cli/command.h"
#include "reconplan/cli/common.h"
#include "reconplan/pipeline/plan_config.h"
#include "reconplan/util/error.h"

namespace reconplan::cli {
namespace {

struct SweepCommandOptions {
  std::string sweep_file;
  ConfigOptions config;
  std::vector<std::string> axes;
  std::vector<std::uint64_t> seeds;
  int parallel = 0;  ///< 0: the sweep file's (default 1)
  std::string output_dir = "out/sweep";
  bool dry_run = false;
};

SweepPlan make_plan(const SweepCommandOptions& o) {
  SweepPlan plan = o.sweep_file.empty() ? SweepPlan{} : read_sweep_plan(o.sweep_file);
  if (!o.config.config_file.empty()) plan.config = std::filesystem::absolute(o.config.config_file);
  if (!plan.config.empty()) plan.config = std::filesystem::absolute(plan.config);
  for (const std::string& s : o.config.overrides) plan.shared_overrides.push_back(s);
  for (const std::string& a : o.axes) plan.axes.push_back(parse_sweep_axis(a));
  if (!o.seeds.empty()) plan.seeds = o.seeds;
  if (o.parallel > 0) plan.parallel = o.parallel;
  for (const std::string& p : o.config.plugin_paths) plan.plugin_paths.push_back(std::filesystem::absolute(p).string());
  return plan;
}

/// Loads and validates every run's config, so that a typo fails now and not after hours of runs.
void validate_runs(const SweepPlan& plan, const std::vector<SweepRunSpec>& runs) {
  ConfigOptions options;
  options.config_file = plan.config.string();
  options.plugin_paths = plan.plugin_paths;
  const ConfigNode first = load_config_from_options(options);
  const PluginRegistry registry = discover_plugins(options, first);
  for (const SweepRunSpec& run : runs) {
    options.overrides = run.overrides;
    try {
      validate_plan_config(load_config_from_options(options), registry);
    } catch (const Error& e) {
      throw ConfigError("sweep: " + run.name + " (" + describe_config_origin(options) + "): " + e.what());
    }
  }
}

int run_sweep_command(const SweepCommandOptions& o) {
  const SweepPlan plan = make_plan(o);
  const std::vector<SweepRunSpec> runs = expand_sweep(plan);
  validate_runs(plan, runs);
  spdlog::info("sweep: {} runs ({} axes × {} seeds), {} at a time, into {}", runs.size(), plan.axes.size(),
               plan.seeds.size(), plan.parallel, o.output_dir);
  if (o.dry_run) {
    for (const SweepRunSpec& run : runs) {
      std::printf("%s:", run.name.c_str());
      for (const std::string& s : run.overrides) std::printf(" --set %s", s.c_str());
      std::printf("\n");
    }
    return 0;
  }
  const std::filesystem::path out = o.output_dir;
  const std::vector<SweepRow> rows = run_sweep(current_executable(), plan, runs, out);
  const std::filesystem::path csv = out / "sweep.csv";
  std::ofstream(csv) << sweep_csv(plan, rows);
  const auto plots = write_sweep_plots(plan, rows, out);
  std::size_t failed = 0;
  for (const SweepRow& row : rows) failed += row.exit_code != 0;
  std::printf("sweep: %zu runs, %zu failed; table %s", rows.size(), failed, csv.string().c_str());
  for (const auto& p : plots) std::printf(", %s", p.string().c_str());
  std::printf("\n");
  return failed == 0 ? 0 : 1;
}

const CommandRegistration kSweep{
    "sweep", "Ablation sweep: a grid of --set overrides × seeds, each a plan run, collected into CSV and SVG plots", 62,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<SweepCommandOptions>();
      sub.add_option("sweep_file", o->sweep_file, "Sweep file (YAML, see configs/sweeps/); optional");
      add_config_options(sub, o->config);
      sub.add_option("--axis", o->axes, "A sweep axis KEY=V1,V2,... (repeatable)")
          ->type_name("KEY=VALUES")->allow_extra_args(false);
      sub.add_option("--seeds", o->seeds, "Seeds of the runs, e.g. --seeds 1,2,3")->delimiter(',');
      sub.add_option("-j,--parallel", o->parallel, "Runs at the same time")->check(CLI::PositiveNumber);
      sub.add_option("-o,--output", o->output_dir, "Output directory (default out/sweep)");
      sub.add_flag("--dry-run", o->dry_run, "Validate and list the runs without running them");
      return [o] { return run_sweep_command(*o); };
    }};

}  // namespace
}  // namespace reconplan::cli
