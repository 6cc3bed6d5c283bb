#pragma once
// The map of a georeferenced plan, in the plan's local metres so that the page needs no map
// projection: latitude/longitude grid lines traced through the exact transform, the geofence
// polygons, and an affine lon/lat → local fit (with its worst error over the area) for placing
// Web-Mercator tiles when the user configured a tile URL.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "reconplan/geometry/types.h"
#include "reconplan/report/geo_frame.h"

namespace reconplan::report {

struct MapLayerOptions {
  std::string tile_url;          ///< XYZ template ({z}/{x}/{y}); empty: no tiles (the default)
  std::string tile_attribution;  ///< shown under the map with tiles
};

/// `area_lo`/`area_hi`: the local (x, y) extent to cover; `z`: a representative height.
nlohmann::json map_layer_json(const GeoFrame& frame, const Vec2d& area_lo, const Vec2d& area_hi, double z,
                              const MapLayerOptions& options);

/// The geofence of the plan's airspace section (airspace.geofence_file, resolved against the
/// working directory, then the output directory) as local polygons: {"include": [[x, y, ...]],
/// "exclude": [...]}; null when none is configured.
nlohmann::json geofence_json(const nlohmann::json& summary, const std::filesystem::path& output_dir);

}  // namespace reconplan::report
