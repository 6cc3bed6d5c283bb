// `reconplan report OUT_DIR`: writes OUT_DIR/report.html for an existing plan (what `reconplan
// plan` writes at its end), e.g. to add map tiles or change the display budgets.
#include <iostream>
#include <memory>

#include "reconplan/cli/command.h"
#include "reconplan/report/plan_report.h"
#include "reconplan/util/error.h"

namespace reconplan::cli {
namespace {

struct ReportCommandOptions {
  std::string output_dir;
  report::ReportOptions report;
};

int run_report_command(const ReportCommandOptions& o) {
  if (!o.report.map.tile_url.empty() &&
      (o.report.map.tile_url.find("{z}") == std::string::npos || o.report.map.tile_url.find("{x}") == std::string::npos ||
       o.report.map.tile_url.find("{y}") == std::string::npos)) {
    throw InputError("--tiles '" + o.report.map.tile_url +
                     "' is not an XYZ tile URL: it needs {z}, {x} and {y} (e.g. https://tile.openstreetmap.org/{z}/{x}/{y}.png)");
  }
  const auto path = report::write_plan_report(o.output_dir, o.report);
  std::cout << "report: " << std::filesystem::absolute(path).string() << '\n';
  return 0;
}

const CommandRegistration registration{
    "report", "Write report.html (3D view, map, summary, flights, plots) for the plan in OUT_DIR", 15,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<ReportCommandOptions>();
      sub.add_option("OUT_DIR", o->output_dir, "Output directory of `reconplan plan`")->required();
      sub.add_option("--tiles", o->report.map.tile_url,
                     "XYZ tile URL for the map of a georeferenced plan, e.g. https://tile.openstreetmap.org/{z}/{x}/{y}.png "
                     "(default: none; the page then loads nothing from the network)");
      sub.add_option("--tiles-attribution", o->report.map.tile_attribution, "Attribution shown with the tiles");
      sub.add_option("--max-samples", o->report.max_display_samples, "Samples drawn at most (the rest are thinned out)")
          ->check(CLI::Range(std::size_t{1}, std::size_t{50'000'000}));
      sub.add_option("--max-triangles", o->report.max_display_triangles, "Mesh triangles drawn at most (simplified beyond)")
          ->check(CLI::Range(std::size_t{1}, std::size_t{50'000'000}));
      return [o] { return run_report_command(*o); };
    }};

}  // namespace
}  // namespace reconplan::cli
