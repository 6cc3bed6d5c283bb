#pragma once
// Running a sweep: each run is a child process `<reconplan> plan [-c config] --set ... -o <dir>`
// (fork/exec of the reconplan executable, up to `parallel` at a time, each logging to
// <dir>.log.txt), then one CSV row per run from its summary.json and the sweep plots.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/benchmark/sweep_plan.h"

namespace reconplan {

/// What the CSV and the plots take from a run's summary.json: the figures of the last stage that
/// evaluated the views (optimize, else the initial network), absent members as 0.
struct SweepFigures {
  double objective = 0.0;
  double fraction_h_ge_hmax = 0.0;
  double fraction_unseen = 0.0;
  std::uint64_t num_unseen = 0;
  std::size_t views = 0;
  double initial_objective = 0.0;              ///< of the initial network
  std::map<std::string, double> stage_seconds;  ///< the stages of sweep_stage_names() it records
};

struct SweepRow {
  SweepRunSpec run;
  int exit_code = 0;
  double wall_s = 0.0;               ///< of the child process
  double peak_memory_mb = 0.0;       ///< of the child process
  nlohmann::json summary;            ///< its summary.json (null if the run failed)
  std::optional<SweepFigures> figures;  ///< none: the run failed or its summary holds no figures
};

/// The figures of a summary.json, checked once so that the CSV and the plots never meet a member of
/// another type (an edited, foreign or damaged file). None when it has no stage with figures.
/// Throws InputError naming `source` and the member when one the sweep reads has another type.
std::optional<SweepFigures> sweep_figures(const nlohmann::json& summary, const std::string& source);

/// The stages whose seconds the CSV reports (columns stage_<name>_s).
const std::vector<std::string>& sweep_stage_names();

/// Runs every spec (parallel children) and returns the rows in spec order. Runs that fail keep
/// exit_code != 0 and are reported, not thrown. Throws InputError if the output directory
/// cannot be created or the executable cannot be started.
std::vector<SweepRow> run_sweep(const std::filesystem::path& executable, const SweepPlan& plan,
                                const std::vector<SweepRunSpec>& runs, const std::filesystem::path& output_dir);

/// Reads <output_dir>/<run.name>/summary.json into a row (used by run_sweep; exposed for tests). A
/// summary that cannot be read or whose figures have other types is a warning naming the file and
/// marks the row failed (exit code -1).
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
