// `reconplan plan`: the whole pipeline on a config (default: the embedded configs/default.yaml,
// the built-in town-small scene). Prints where the outputs are.
#include <filesystem>
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "reconplan/cli/command.h"
#include "reconplan/cli/common.h"
#include "reconplan/pipeline/plan_pipeline.h"
#include "reconplan/report/plan_report.h"
#include "reconplan/util/error.h"

namespace reconplan::cli {
namespace {

struct PlanCommandOptions {
  ConfigOptions config;
  std::string output_dir;
};

/// report.html of the finished plan. The flight plan is complete without it, so a failure is
/// reported and the command still succeeds; `reconplan report DIR` retries.
std::filesystem::path write_report_of_plan(const std::filesystem::path& output_dir) {
  try {
    return report::write_plan_report(output_dir);
  } catch (const Error& e) {
    spdlog::error("report.html not written: {} (the plan's files are complete; retry with `reconplan report {}`)",
                  e.what(), output_dir.string());
    return {};
  }
}

int run_plan_command(const PlanCommandOptions& o) {
  const ConfigNode root = load_config_from_options(o.config);
  PlanRunOptions options;
  options.output_dir = o.output_dir;
  for (const auto& p : o.config.plugin_paths) options.plugin_paths.emplace_back(p);
  options.config_origin = describe_config_origin(o.config);
  spdlog::info("plan: config {}", options.config_origin);
  const PlanOutcome outcome = run_plan(root, options);
  const std::filesystem::path report = write_report_of_plan(outcome.output_dir);

  const auto& results = outcome.summary["results"];
  std::cout << "\nreconplan plan finished in " << outcome.summary.value("total_seconds", 0.0) << " s\n";
  auto figures_line = [&](const char* stage, const char* label) {
    if (!results.contains(stage) || !results[stage].contains("figures")) return;
    const auto& f = results[stage]["figures"];
    std::cout << "  " << label << ": O = " << f.value("objective", 0.0)
              << ", unseen = " << 100.0 * f.value("fraction_unseen", 0.0) << " %"
              << ", h >= h_max: " << 100.0 * f.value("fraction_h_ge_hmax", 0.0) << " %\n";
  };
  figures_line("initial_views", "initial network");
  figures_line("optimize", "optimized views ");
  if (results.contains("trajectory")) {
    const auto& t = results["trajectory"];
    std::cout << "  flights: " << t["flights"].size() << ", " << t.value("distance_m", 0.0) << " m, "
              << t.value("duration_s", 0.0) / 60.0 << " min, " << t.value("images", 0) << " images\n";
  }
  std::cout << "outputs in " << std::filesystem::absolute(outcome.output_dir).string() << ":\n";
  for (const auto& [name, path] : outcome.summary["outputs"].items()) {
    if (path.is_string()) std::cout << "  " << name << ": " << path.get<std::string>() << '\n';
  }
  if (!report.empty()) std::cout << "open the report in a browser: " << std::filesystem::absolute(report).string() << '\n';
  return 0;
}

const CommandRegistration registration{
    "plan", "Plan views, tour, trajectory and flight missions for a scene (default: the built-in town-small)", 10,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<PlanCommandOptions>();
      add_config_options(sub, o->config);
      sub.add_option("-o,--output", o->output_dir, "Output directory (overrides the config's output_dir)");
      return [o] { return run_plan_command(*o); };
    }};

}  // namespace
}  // namespace reconplan::cli
