// `reconplan export PLAN_DIR`: converts a finished plan (PLAN_DIR/views.{json,csv} and
// PLAN_DIR/trajectory.json, as `plan` writes them) into the mission formats of the config's
// `mission` section (formats, flavour, geodetic_origin), e.g.
//   reconplan export out/default --set 'mission.geodetic_origin={lat: 47.37, lon: 8.54, h: 410}'
//   reconplan export out/default -o out/missions --set 'mission.formats=[qgc, kml]' --set mission.flavour=both
// The plan's georeference (PLAN_DIR/georeference.json, else the one in trajectory.json) gives the
// frame: the input's CRS or the geodetic origin it was planned with; a config's geodetic_origin
// is used only for a plan that has neither; a config's mission.vertical_datum (other than auto)
// replaces the plan's.
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "reconplan/cli/command.h"
#include "reconplan/cli/common.h"
#include "reconplan/mission/plan_files.h"
#include "reconplan/pipeline/output_directory.h"
#include "reconplan/util/error.h"
#include "reconplan/util/termination.h"
#include "reconplan/util/text_file.h"

namespace reconplan::cli {
namespace {

namespace fs = std::filesystem;

struct ExportOptions {
  ConfigOptions config;
  std::string plan_dir;
  std::string output_dir;
};

int run_export(const ExportOptions& options) {
  const fs::path plan_dir(options.plan_dir);
  const ConfigNode config = load_config_from_options(options.config);
  PlanMissionOptions mission = PlanMissionOptions::from_config(config);

  PlanFiles plan = read_plan_files(plan_dir, mission);
  // Written into a staging directory and renamed into place when complete (output_directory.h);
  // its summary.json lists the files and marks the directory as an export that a rerun replaces.
  StagedOutputDirectory output(options.output_dir.empty() ? plan_dir / "export" : fs::path(options.output_dir));
  output.refuse_to_replace(plan_dir, "plan directory");
  const MissionSummary summary = write_missions(plan.views, plan.trajectory, plan.camera, mission.mission, mission.flights,
                                                plan.geofence, output.staging(), plan.frame.get(), std::move(plan.warnings));
  nlohmann::json summary_json = summary.to_json();
  summary_json["command"] = "export";
  summary_json["plan_dir"] = plan_dir.string();
  summary_json["status"] = "complete";
  output.rebase_paths(summary_json);
  write_json_file(output.staging() / "summary.json", summary_json);
  Termination::throw_if_cancelled("before the export was complete; nothing was written");
  output.commit();
  const Trajectory& trajectory = plan.trajectory;
  spdlog::info("export: {} flights, {} images, {:.0f} m, {:.1f} min -> {} files in {}", trajectory.flights.size(),
               trajectory.images, trajectory.distance_m, trajectory.duration_s / 60.0, summary.files.size(),
               output.target().string());
  return 0;
}

const CommandRegistration registration{
    "export", "Convert a finished plan (views + trajectory.json) into mission files (QGC, KML, GeoJSON, Litchi, COLMAP)",
    60, [](CLI::App& sub) -> std::function<int()> {
      auto options = std::make_shared<ExportOptions>();
      sub.add_option("plan_dir", options->plan_dir, "Output directory of `reconplan plan`")->required();
      sub.add_option("-o,--output", options->output_dir, "Where to write (default: PLAN_DIR/export)");
      add_config_options(sub, options->config);
      return [options] { return run_export(*options); };
    }};

}  // namespace
}  // namespace reconplan::cli
