// `reconplan export PLAN_DIR`: converts a finished plan (PLAN_DIR/views.{json,csv} and
// PLAN_DIR/trajectory.json, as `plan` writes them) into the mission formats of the config's
// `mission` section (formats, flavour, geodetic_origin), e.g.
//   reconplan export out/default --set 'mission.geodetic_origin={lat: 47.37, lon: 8.54, h: 410}'
//   reconplan export out/default -o out/missions --set 'mission.formats=[qgc, kml]' --set mission.flavour=both
// The plan's georeference (PLAN_DIR/georeference.json, else the one in trajectory.json) gives the
// frame: the input's CRS or the geodetic origin it was planned with; a config's geodetic_origin
// is used only for a plan that has neither; a config's mission.vertical_datum (other than auto)
// replaces the plan's.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "reconplan/cli/command.h"
#include "reconplan/cli/common.h"
#include "reconplan/io/view_io.h"
#include "reconplan/mission/plan_missions.h"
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

nlohmann::json read_json_file(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError("export: " + path.string() + " is a directory, not a JSON file");
  std::ifstream in(path);
  if (!in) throw InputError("export: cannot open " + path.string() + " (is this a plan output directory?)");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("export: " + path.string() + " is not valid JSON: " + e.what());
  }
}

/// [x, y, z] at `key` of the object `j`; anything else is an InputError naming the key. (The
/// unchecked operator[] of a const json is undefined behaviour on a missing key or another type.)
Vec3d vec3_at(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_array() || it->size() != 3 ||
      !std::all_of(it->begin(), it->end(), [](const nlohmann::json& v) { return v.is_number(); })) {
    throw InputError(where + "." + key + ": expected [x, y, z] (three numbers)");
  }
  return Vec3d((*it)[0].get<double>(), (*it)[1].get<double>(), (*it)[2].get<double>());
}

Camera camera_from(const nlohmann::json& trajectory, const fs::path& path) {
  Camera camera;
  if (!trajectory.contains("camera")) return camera;
  const auto& c = trajectory.at("camera");
  if (!c.is_object()) throw InputError("export: " + path.string() + ": camera: expected an object");
  camera.name = c.value("name", camera.name);
  camera.sensor_width_mm = c.value("sensor_width_mm", camera.sensor_width_mm);
  camera.sensor_height_mm = c.value("sensor_height_mm", camera.sensor_height_mm);
  camera.focal_length_mm = c.value("focal_length_mm", camera.focal_length_mm);
  camera.width_px = c.value("width_px", camera.width_px);
  camera.height_px = c.value("height_px", camera.height_px);
  camera.check();
  return camera;
}

int run_export(const ExportOptions& options) {
  const fs::path plan_dir(options.plan_dir);
  const ConfigNode config = load_config_from_options(options.config);
  PlanMissionOptions mission = PlanMissionOptions::from_config(config);

  const fs::path trajectory_path = plan_dir / "trajectory.json";
  const nlohmann::json trajectory_json = read_json_file(trajectory_path);
  if (!trajectory_json.is_object()) {
    throw InputError("export: " + trajectory_path.string() + ": expected a JSON object (a reconplan trajectory)");
  }
  const Trajectory trajectory = trajectory_from_json(trajectory_json);
  fs::path views_path = plan_dir / "views.json";
  if (!fs::exists(views_path)) views_path = plan_dir / "views.csv";
  if (!fs::exists(views_path)) throw InputError("export: " + plan_dir.string() + " has no views.json or views.csv");
  const std::vector<ViewPose> views = read_views(views_path);
  for (const Flight& f : trajectory.flights) {
    for (auto v : f.views) {
      if (v >= views.size()) {
        throw InputError("export: " + trajectory_path.string() + " refers to view " + std::to_string(v) + " but " +
                         views_path.string() + " has " + std::to_string(views.size()) + " views");
      }
    }
  }
  std::optional<Box3d> geofence;
  Camera camera;
  std::unique_ptr<GeodeticFrame> frame;
  std::vector<std::string> warnings;
  // Checked accessors only: .at/.value/.get throw json::exception on a wrong type, which is
  // turned into one error naming the file below.
  try {
    nlohmann::json georeference;
    if (fs::exists(plan_dir / "georeference.json")) {
      georeference = read_json_file(plan_dir / "georeference.json");
    } else if (trajectory_json.contains("georeference") && trajectory_json.at("georeference").is_object()) {
      georeference = trajectory_json.at("georeference");
    }
    if (georeference.is_object()) {
      // A datum given now wins (e.g. after the warning that heights were taken as EGM96).
      if (mission.mission.vertical_datum != "auto") georeference["vertical_datum_option"] = mission.mission.vertical_datum;
      frame = frame_from_json(georeference);
      spdlog::info("export: the plan's georeference ({})", georeference.value("kind", std::string()));
    } else {
      if (!mission.mission.geodetic_origin && trajectory_json.contains("geodetic_origin") &&
          trajectory_json.at("geodetic_origin").is_object()) {  // a plan written before georeference.json
        const auto& o = trajectory_json.at("geodetic_origin");
        mission.mission.geodetic_origin =
            GeodeticOrigin{o.at("lat").get<double>(), o.at("lon").get<double>(), o.value("h", 0.0)};
        spdlog::info("export: using the geodetic origin stored in {}", trajectory_path.string());
      }
      frame = resolve_geodetic_frame(mission.mission, nullptr, warnings);
    }
    FlightOptions& flights = mission.flights;
    flights.vehicle.horizontal_speed_mps = trajectory_json.value("max_speed_mps", flights.vehicle.horizontal_speed_mps);
    flights.waypoint_hold_s = trajectory_json.value("waypoint_hold_s", flights.waypoint_hold_s);
    // The plan's gimbal and vehicle (trajectory.json details), so the missions match its timing.
    const nlohmann::json details = trajectory_json.value("details", nlohmann::json::object());
    if (details.contains("gimbal")) {
      const auto& g = details.at("gimbal");
      flights.gimbal = Gimbal{g.value("min_pitch_deg", flights.gimbal.min_pitch_deg),
                              g.value("max_pitch_deg", flights.gimbal.max_pitch_deg),
                              g.value("rate_deg_s", flights.gimbal.rate_deg_s)};
    }
    if (details.contains("vehicle"))
      flights.vehicle.yaw_rate_deg_s = details.at("vehicle").value("yaw_rate_deg_s", flights.vehicle.yaw_rate_deg_s);
    flights.check();
    if (trajectory_json.contains("geofence_enu")) {
      const auto& g = trajectory_json.at("geofence_enu");
      const std::string where = "export: " + trajectory_path.string() + ": geofence_enu";
      if (!g.is_object()) throw InputError(where + ": expected an object {\"min\": [x, y, z], \"max\": [x, y, z]}");
      geofence = Box3d(vec3_at(g, "min", where), vec3_at(g, "max", where));
    }
    camera = camera_from(trajectory_json, trajectory_path);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("export: " + trajectory_path.string() + ": unexpected content (" + e.what() +
                     "); re-run `reconplan plan` to write a fresh trajectory.json");
  }
  // Written into a staging directory and renamed into place when complete (output_directory.h);
  // its summary.json lists the files and marks the directory as an export that a rerun replaces.
  StagedOutputDirectory output(options.output_dir.empty() ? plan_dir / "export" : fs::path(options.output_dir));
  output.refuse_to_replace(plan_dir, "plan directory");
  const MissionSummary summary = write_missions(views, trajectory, camera, mission.mission, mission.flights, geofence,
                                                output.staging(), frame.get(), std::move(warnings));
  nlohmann::json summary_json = summary.to_json();
  summary_json["command"] = "export";
  summary_json["plan_dir"] = plan_dir.string();
  summary_json["status"] = "complete";
  output.rebase_paths(summary_json);
  write_json_file(output.staging() / "summary.json", summary_json);
  Termination::throw_if_cancelled("before the export was complete; nothing was written");
  output.commit();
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
