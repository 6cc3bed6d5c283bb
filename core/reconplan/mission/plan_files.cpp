#include "reconplan/mission/plan_files.h"

#include <algorithm>
#include <fstream>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "reconplan/io/view_io.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;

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

/// The frame of the plan's georeference, else of the geodetic origin of an older trajectory.json
/// or of the config.
std::unique_ptr<GeodeticFrame> frame_of(const fs::path& plan_dir, const nlohmann::json& trajectory_json,
                                        const fs::path& trajectory_path, MissionOptions& mission,
                                        std::vector<std::string>& warnings) {
  nlohmann::json georeference;
  if (fs::exists(plan_dir / "georeference.json")) {
    georeference = read_json_file(plan_dir / "georeference.json");
  } else if (trajectory_json.contains("georeference") && trajectory_json.at("georeference").is_object()) {
    georeference = trajectory_json.at("georeference");
  }
  if (georeference.is_object()) {
    // A datum given now wins (e.g. after the warning that heights were taken as EGM96).
    if (mission.vertical_datum != "auto") georeference["vertical_datum_option"] = mission.vertical_datum;
    auto frame = frame_from_json(georeference);
    spdlog::info("export: the plan's georeference ({})", georeference.value("kind", std::string()));
    return frame;
  }
  if (!mission.geodetic_origin && trajectory_json.contains("geodetic_origin") &&
      trajectory_json.at("geodetic_origin").is_object()) {  // a plan written before georeference.json
    const auto& o = trajectory_json.at("geodetic_origin");
    mission.geodetic_origin = GeodeticOrigin{o.at("lat").get<double>(), o.at("lon").get<double>(), o.value("h", 0.0)};
    spdlog::info("export: using the geodetic origin stored in {}", trajectory_path.string());
  }
  return resolve_geodetic_frame(mission, nullptr, warnings);
}

/// The plan's vehicle, gimbal and hold time (trajectory.json and its details), into `flights`.
void read_flight_timing(const nlohmann::json& trajectory_json, FlightOptions& flights) {
  flights.vehicle.horizontal_speed_mps = trajectory_json.value("max_speed_mps", flights.vehicle.horizontal_speed_mps);
  flights.waypoint_hold_s = trajectory_json.value("waypoint_hold_s", flights.waypoint_hold_s);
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
}

}  // namespace

PlanFiles read_plan_files(const fs::path& plan_dir, PlanMissionOptions& mission) {
  PlanFiles plan;
  const fs::path trajectory_path = plan_dir / "trajectory.json";
  const nlohmann::json trajectory_json = read_json_file(trajectory_path);
  if (!trajectory_json.is_object()) {
    throw InputError("export: " + trajectory_path.string() + ": expected a JSON object (a reconplan trajectory)");
  }
  plan.trajectory = trajectory_from_json(trajectory_json);
  plan.views_path = plan_dir / "views.json";
  if (!fs::exists(plan.views_path)) plan.views_path = plan_dir / "views.csv";
  if (!fs::exists(plan.views_path)) throw InputError("export: " + plan_dir.string() + " has no views.json or views.csv");
  plan.views = read_views(plan.views_path);
  for (const Flight& f : plan.trajectory.flights) {
    for (auto v : f.views) {
      if (v >= plan.views.size()) {
        throw InputError("export: " + trajectory_path.string() + " refers to view " + std::to_string(v) + " but " +
                         plan.views_path.string() + " has " + std::to_string(plan.views.size()) + " views");
      }
    }
  }
  // Checked accessors only: .at/.value/.get throw json::exception on a wrong type, which is
  // turned into one error naming the file here.
  try {
    plan.frame = frame_of(plan_dir, trajectory_json, trajectory_path, mission.mission, plan.warnings);
    read_flight_timing(trajectory_json, mission.flights);
    if (trajectory_json.contains("geofence_enu")) {
      const auto& g = trajectory_json.at("geofence_enu");
      const std::string where = "export: " + trajectory_path.string() + ": geofence_enu";
      if (!g.is_object()) throw InputError(where + ": expected an object {\"min\": [x, y, z], \"max\": [x, y, z]}");
      plan.geofence = Box3d(vec3_at(g, "min", where), vec3_at(g, "max", where));
    }
    plan.camera = camera_from(trajectory_json, trajectory_path);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("export: " + trajectory_path.string() + ": unexpected content (" + e.what() +
                     "); re-run `reconplan plan` to write a fresh trajectory.json");
  }
  return plan;
}

}  // namespace reconplan
