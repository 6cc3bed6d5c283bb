#include "reconplan/pipeline/plan_config.h"

#include <algorithm>

#include "reconplan/airspace/min_distance_airspace.h"
#include "reconplan/engine/engine_config.h"
#include "reconplan/mission/mission_options.h"
#include "reconplan/pipeline/camera_section.h"
#include "reconplan/planning/engine_session.h"
#include "reconplan/planning/initial_views_config.h"
#include "reconplan/proxy/proxy_builder.h"
#include "reconplan/scene/scene_config.h"
#include "reconplan/trajectory/trajectory_options.h"
#include "reconplan/util/error.h"

namespace reconplan {

const std::vector<std::string>& plan_config_sections() {
  static const std::vector<std::string> sections{
      "seed",   "output_dir", "scene",   "proxy",         "camera",    "sampling",   "engine",  "heuristic",
      "backend", "airspace",  "initial_views", "optimizer", "tour",      "trajectory", "flights", "mission",
      "plugins"};
  return sections;
}

bool section_disabled(const ConfigNode* section) {
  return section == nullptr || section->is_null() || (section->is_scalar() && section->text() == "none");
}

ParameterSchema plan_airspace_schema() {
  ParameterSchema schema = airspace_schema();
  proxy::add_height_map_airspace_parameters(schema);
  schema.real("ceiling_above_takeoff_m", 0.0).range(0.0, 10000.0).with_unit("m")
      .describe("a second ceiling, this far above the ground at the take-off point (flights.home); 0 = none "
                "(only ceiling_above_ground_m, measured from the ground below the drone)");
  return schema;
}

namespace {

const ConfigNode& section_or_null(const ConfigNode& root, const std::string& key) {
  static const ConfigNode null_node;
  const ConfigNode* node = root.find(key);
  return node ? *node : null_node;
}

// Safety settings that would otherwise be silently ignored or silently overridden.
void check_safety_settings(const ParameterSet& airspace, const ParameterSet& initial_views) {
  const bool height_map = airspace.get_string("model") == "height_map";
  if (!height_map && !airspace.get_string("geofence_file").empty()) {
    airspace.fail("geofence_file", "geofence_file is honoured by the height_map airspace only, and model is '" +
                                       airspace.get_string("model") +
                                       "': set airspace.model: height_map, or remove geofence_file");
  }
  // The views of the initial network fly at altitude_m above the proxy's ground; above the
  // ceiling every one of them would be pushed down (or dropped) without the user knowing why.
  const double ceiling = airspace.get_real("ceiling_above_ground_m");
  const double altitude = initial_views.get_real("altitude_m");
  if (initial_views.get_real("target_gsd_m") == 0.0 && altitude > ceiling) {
    initial_views.fail("altitude_m", "altitude_m (" + std::to_string(altitude) +
                                         " m) is above the airspace ceiling (airspace.ceiling_above_ground_m = " +
                                         std::to_string(ceiling) + " m): lower altitude_m or raise the ceiling");
  }
}

}  // namespace

void validate_plan_config(const ConfigNode& root, const PluginRegistry& registry) {
  if (!root.is_map()) throw ConfigError(root.location().str() + ": a plan config must be a map of sections");
  const auto& known = plan_config_sections();
  for (const std::string& key : root.keys()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      const std::string near = nearest_match(key, known);
      throw ConfigError(root.key_location(key).str() + ": unknown section '" + key + "'" +
                        (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                        "; valid sections are listed in configs/default.yaml");
    }
  }
  if (const ConfigNode* seed = root.find("seed")) {
    if (seed->as_int() < 0) throw ConfigError(seed->location().str() + ": seed must be ≥ 0");
  }
  if (const ConfigNode* out = root.find("output_dir")) {
    if (!out->is_scalar() || out->text().empty()) {
      throw ConfigError(out->location().str() + ": output_dir must be a non-empty path");
    }
  }

  bind_parameters(scene_schema(), section_or_null(root, "scene"), "scene");
  bind_parameters(proxy_schema(), section_or_null(root, "proxy"), "proxy");
  bind_parameters(camera_schema(), section_or_null(root, "camera"), "camera");
  bind_parameters(sampling_schema(), section_or_null(root, "sampling"), "sampling");
  bind_parameters(engine_schema(), section_or_null(root, "engine"), "engine");
  const ParameterSet airspace = bind_parameters(plan_airspace_schema(), section_or_null(root, "airspace"), "airspace");
  const ParameterSet initial_views =
      bind_parameters(initial_views_schema(), section_or_null(root, "initial_views"), "initial_views");
  check_safety_settings(airspace, initial_views);
  TrajectoryOptions::from_config(section_or_null(root, "trajectory"));
  FlightOptions::from_config(section_or_null(root, "flights"));
  MissionOptions::from_config(section_or_null(root, "mission"));

  registry.bind_section(PluginKind::Heuristic, section_or_null(root, "heuristic"), "heuristic");
  const ConfigNode& backend = section_or_null(root, "backend");
  // `backend: auto` is resolved at run time (cuda where a usable device exists, else cpu).
  if (!(backend.is_scalar() && backend.text() == "auto")) {
    registry.bind_section(PluginKind::Backend, backend, "backend");
  }
  for (auto [key, kind] : {std::pair{"optimizer", PluginKind::Optimizer}, std::pair{"tour", PluginKind::Tour}}) {
    const ConfigNode* node = root.find(key);
    if (!section_disabled(node)) registry.bind_section(kind, *node, key);
  }
}

}  // namespace reconplan
