#include "reconplan/report/plan_outputs.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "reconplan/config/config_node.h"
#include "reconplan/io/view_io.h"
#include "reconplan/pipeline/camera_section.h"
#include "reconplan/util/error.h"

namespace reconplan::report {
namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json read_json(const std::filesystem::path& path) {
  try {
    return nlohmann::json::parse(read_text(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError("'" + path.string() + "' is not valid JSON: " + e.what());
  }
}

Camera camera_of(const ConfigNode& root) {
  static const ConfigNode kNull;
  const ConfigNode* section = root.find("camera");
  return camera_from_parameters(bind_parameters(camera_schema(), section ? *section : kNull, "camera"));
}

/// A number the report only displays (d_max, the angle limit): the default when the summary has
/// none or something else there (an edited or foreign file), never an exception.
double number_or(const nlohmann::json& object, const char* key, double fallback) {
  if (!object.is_object()) return fallback;
  const auto it = object.find(key);
  return it != object.end() && it->is_number() && std::isfinite(it->get<double>()) ? it->get<double>() : fallback;
}

}  // namespace

PlanOutputs read_plan_outputs(const std::filesystem::path& dir) {
  PlanOutputs o;
  o.dir = dir;
  if (!std::filesystem::is_regular_file(dir / "summary.json")) {
    throw InputError("'" + dir.string() + "' is not the output directory of a plan (no summary.json); "
                     "run `reconplan plan -o " + dir.string() + "` first");
  }
  o.summary = read_json(dir / "summary.json");
  if (!o.summary.is_object()) {
    throw InputError("'" + (dir / "summary.json").string() + "': expected a JSON object (a reconplan summary)");
  }
  if (std::filesystem::is_regular_file(dir / "config.yaml")) {
    o.config_yaml = read_text(dir / "config.yaml");
    o.camera = camera_of(parse_yaml_file(dir / "config.yaml"));
  }
  // `reconplan plan` records the engine under results, `reconplan evaluate` at the top level.
  const nlohmann::json engine = o.summary.value(
      "/results/engine"_json_pointer, o.summary.value("/engine"_json_pointer, nlohmann::json::object()));
  o.max_view_distance_m = number_or(engine, "max_distance_m", 0.0);
  const nlohmann::json engine_config = o.summary.value("/config/engine"_json_pointer, nlohmann::json::object());
  o.max_observation_angle_deg = number_or(engine_config, "max_observation_angle_deg", o.max_observation_angle_deg);

  if (std::filesystem::is_regular_file(dir / "views.json")) o.views = read_views(dir / "views.json");
  else if (std::filesystem::is_regular_file(dir / "views.csv")) o.views = read_views(dir / "views.csv");  // evaluate
  if (std::filesystem::is_regular_file(dir / "trajectory.json")) {
    o.trajectory = trajectory_from_json(read_json(dir / "trajectory.json"));
  }
  for (const char* name : {"scene.ply", "proxy.ply"}) {
    if (std::filesystem::is_regular_file(dir / name)) {
      o.mesh = read_mesh(dir / name);
      o.mesh_file = name;
      break;
    }
  }
  if (std::filesystem::is_regular_file(dir / "initial_samples.ply")) {
    o.initial_samples = read_point_cloud_ply(dir / "initial_samples.ply");
  }
  if (std::filesystem::is_regular_file(dir / "samples.ply")) o.samples = read_point_cloud_ply(dir / "samples.ply");
  if (o.initial_samples && o.samples && o.initial_samples->positions.size() != o.samples->positions.size()) {
    throw InputError("'" + (dir / "initial_samples.ply").string() + "' and samples.ply hold different sample sets (" +
                     std::to_string(o.initial_samples->positions.size()) + " and " +
                     std::to_string(o.samples->positions.size()) + " points): they are not of the same plan");
  }
  for (const char* name : {"initial_h_histogram.svg", "h_histogram.svg", "objective.svg"}) {
    if (std::filesystem::is_regular_file(dir / name)) o.plots.push_back({name, read_text(dir / name)});
  }
  return o;
}

}  // namespace reconplan::report
