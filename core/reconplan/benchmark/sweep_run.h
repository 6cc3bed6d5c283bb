#pragma once
// Running a sweep: each run is a child process `<reconplan> plan [-c config] --set ... -o <dir>`
// (fork/exec of the reconplan executable, up to `parallel` at a time, each logging to
// <dir>.log.txt), then one CSV row per run from its summary.json and the sweep plots.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/benchmark/sweep_plan.h"

namespace reconplan {

struct SweepRow {
  SweepRunSpec run;
  int exit_code = 0;
  double wall_s = 0.0;               ///< of the child process
  double peak_memory_mb = 0.0;       ///< of the child process
  nlohmann::json summary;            ///< its summary.json (null if the run failed)
};

/// The stages whose seconds the CSV reports (columns stage_<name>_s).
const std::vector<std::string>& sweep_stage_names();

/// Runs every spec (parallel children) and returns the rows in spec order. Runs that fail keep
/// exit_code != 0 and are reported, not thrown. Throws InputError if the output directory
/// cannot be created or the executable cannot be started.
std::vector<SweepRow> run_sweep(const std::filesystem::path& executable, const SweepPlan& plan,
                                const std::vector<SweepRunSpec>& runs, const std::filesystem::path& output_dir);

/// Reads <output_dir>/<run.name>/summary.json into a row (used by run_sweep; exposed for tests).
SweepRow collect_sweep_row(const SweepRunSpec& run, const std::filesystem::path& output_dir, int exit_code,
                           double wall_s);

/// One line per run: run, the axes, seed, status, O, fraction h ≥ h_max, unseen, views, wall
/// time and the seconds per stage.
std::string sweep_csv(const SweepPlan& plan, const std::vector<SweepRow>& rows);

/// objective_vs_views.svg, fraction_vs_views.svg and time_vs_views.svg in `dir`, one series per
/// value combination of the axes other than `x_axis_keys` (the axes that change the view count),
/// averaged over seeds. Returns the paths written (none if no run succeeded).
std::vector<std::filesystem::path> write_sweep_plots(const SweepPlan& plan, const std::vector<SweepRow>& rows,
                                                     const std::filesystem::path& dir);

}  // namespace reconplan
