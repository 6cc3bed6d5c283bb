#include "reconplan/mission/plan_files.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <fmt/format.h>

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
  std::string source;
  if (fs::exists(plan_dir / "georeference.json")) {
    source = "export: " + (plan_dir / "georeference.json").string();
    georeference = read_json_file(plan_dir / "georeference.json");
  } else if (trajectory_json.contains("georeference") && trajectory_json.at("georeference").is_object()) {
    source = "export: " + trajectory_path.string() + ": georeference";
    georeference = trajectory_json.at("georeference");
  }
  if (georeference.is_object()) {
    // A datum given now wins (e.g. after the warning that heights were taken as EGM96).
    if (mission.vertical_datum != "auto") georeference["vertical_datum_option"] = mission.vertical_datum;
    auto frame = frame_from_json(georeference, source);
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

std::string format_point(const Vec3d& p) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x(), p.y(), p.z()); }

/// The numbers a mission is made of must be ones a plan can produce: finite, and every position
/// inside the plan's own airspace box (geofence_enu, with a millimetre for rounding; positions
/// beyond 1e8 m are refused by trajectory_from_json already). Anything else means the file was
/// edited or corrupted, and a mission made from it would fly where nobody planned (a waypoint at
/// x = 1e300 became latitude 0, longitude 98.54 and a NaN speed in the Litchi mission).
class PlanGeometryCheck {
 public:
  PlanGeometryCheck(const std::optional<Box3d>& box, std::string file) : box_(box), file_(std::move(file)) {}

  void position(const Vec3d& p, const std::string& what) const {
    if (!p.allFinite()) fail(what + " is not a finite position");
    constexpr double kRoundingM = 1e-3;  // the box is written from floats, the positions from doubles
    if (box_ && ((p - box_->min()).minCoeff() < -kRoundingM || (box_->max() - p).minCoeff() < -kRoundingM)) {
      fail(what + " at " + format_point(p) + " lies outside the plan's airspace box geofence_enu " +
           format_point(box_->min()) + " - " + format_point(box_->max()));
    }
  }

  void pose(const Vec3d& p, double yaw_deg, double pitch_deg, const std::string& what) const {
    position(p, what);
    value(yaw_deg, what + " yaw_deg");
    value(pitch_deg, what + " pitch_deg");
  }

  void value(double v, const std::string& what, bool non_negative = false) const {
    if (!std::isfinite(v) || (non_negative && v < 0))
      fail(what + " = " + fmt::format("{}", v) + " is not a finite" + (non_negative ? " non-negative" : "") +
           " number");
  }

  void view_index(std::int64_t view, std::size_t views, bool required, const std::string& what) const {
    if ((required || view != -1) && (view < 0 || static_cast<std::uint64_t>(view) >= views))
      fail(what + " refers to view " + std::to_string(view) + " of " + std::to_string(views));
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError("export: " + file_ + ": " + message +
                     "; the file was edited or is corrupt: re-run `reconplan plan`");
  }

  std::optional<Box3d> box_;
  std::string file_;
};

void check_plan_geometry(const PlanFiles& plan, const fs::path& trajectory_path) {
  const PlanGeometryCheck check(plan.geofence, trajectory_path.string());
  const Trajectory& t = plan.trajectory;
  check.position(t.home, "home");
  check.value(t.home_ground_z, "home_ground_z");
  check.value(t.distance_m, "distance_m", true);
  check.value(t.duration_s, "duration_s", true);
  for (std::size_t f = 0; f < t.flights.size(); ++f) {
    const Flight& flight = t.flights[f];
    const std::string where = "flight " + std::to_string(f + 1);
    check.value(flight.distance_m, where + " distance_m", true);
    check.value(flight.duration_s, where + " duration_s", true);
    for (std::size_t i = 0; i < flight.waypoints.size(); ++i) {
      const Waypoint& w = flight.waypoints[i];
      const std::string what = where + ", waypoint " + std::to_string(i + 1);
      check.pose(w.position, w.yaw_deg, w.pitch_deg, what);
      check.value(w.hold_s, what + " hold_s", true);
      check.value(w.turn_s, what + " turn_s", true);
      check.view_index(w.view, plan.views.size(), w.kind == WaypointKind::View, what);
    }
    for (std::size_t i = 0; i < flight.samples.size(); ++i) {
      const PathSample& sample = flight.samples[i];
      const std::string what = where + ", sample " + std::to_string(i + 1);
      check.pose(sample.position, sample.yaw_deg, sample.pitch_deg, what);
      check.value(sample.distance_m, what + " distance_m", true);
      check.view_index(sample.view, plan.views.size(), false, what);
    }
  }
  const PlanGeometryCheck views_check(plan.geofence, plan.views_path.string());
  for (std::size_t v = 0; v < plan.views.size(); ++v)
    views_check.position(plan.views[v].position, "view " + std::to_string(v));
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
  if (!fs::exists(plan.views_path))
    throw InputError("export: " + plan_dir.string() + " has no views.json or views.csv");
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
  } catch (const ConfigError& e) {
    // The checks of the camera, gimbal and vehicle (and of an older plan's geodetic origin) name
    // the config keys that normally carry those values; here they came from the plan's file
    // (found by fuzz_plan_files: a gimbal range min = max in details.gimbal).
    throw InputError("export: " + trajectory_path.string() + ": a value the plan cannot have written: " + e.what() +
                     "; re-run `reconplan plan` to write a fresh trajectory.json");
  }
  check_plan_geometry(plan, trajectory_path);
  return plan;
}

}  // namespace reconplan
