#include "reconplan/pipeline/config_sections.h"

#include <fmt/format.h>

#include "reconplan/engine/engine_config.h"
#include "reconplan/mission/geodetic.h"
#include "reconplan/mission/mission_options.h"
#include "reconplan/pipeline/camera_section.h"
#include "reconplan/pipeline/plan_config.h"
#include "reconplan/planning/engine_session.h"
#include "reconplan/planning/initial_views_config.h"
#include "reconplan/proxy/proxy_builder.h"
#include "reconplan/scene/scene_config.h"
#include "reconplan/trajectory/trajectory_options.h"

namespace reconplan {

std::vector<ConfigSectionDoc> core_config_sections() {
  return {
      {"scene", "the built-in procedural scene or a mesh file to plan on", scene_schema(), ""},
      {"proxy", "the scene proxy (§4.1) built from a capture, mesh, point cloud, DSM or CityJSON model", proxy_schema(),
       ""},
      {"camera", "the camera: a preset with fields replaced", camera_schema(), ""},
      {"sampling", "surface samples on the proxy", sampling_schema(), ""},
      {"engine", "the reconstructability engine (objective, visibility, orientation search)", engine_schema(), ""},
      {"airspace", "where the drone may fly: the min_distance or height_map model", plan_airspace_schema(), ""},
      {"initial_views", "the initial camera network", initial_views_schema(), ""},
      {"trajectory", "the B-spline trajectory through the tour", TrajectoryOptions::schema(), ""},
      {"flights", "the split into battery-limited flights", FlightOptions::schema(),
       "`home`: `auto` (the default) or `[x, y, z]` in ENU metres."},
      {"mission", "the mission files written", MissionOptions::schema(),
       fmt::format(
           "`formats`: `all` (the default) or a list of `views_csv`, `views_json`, `trajectory_csv`, "
           "`trajectory_json`, `qgc`, `kml`, `geojson`, `litchi`, `colmap`. `geodetic_origin`: `{{lat, lon, h}}` "
           "(degrees, metres; h within [{:.0f}, {:.0f}] m), the place of local (0, 0, 0) for an input without CRS.",
           GeodeticOrigin::kMinHeightM, GeodeticOrigin::kMaxHeightM)},
  };
}

}  // namespace reconplan
