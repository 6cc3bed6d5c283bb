#pragma once
// Where the plan's local frame (metres, x east, y north) lies on Earth, for the report's map, in
// the order the mission writers use: the proxy's reference system (a CityJSON model, DSM or cloud
// in a projected CRS), else the config's mission.geodetic_origin (a tangent plane), else none.
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "reconplan/geometry/types.h"

namespace reconplan::report {

class GeoFrame {
 public:
  virtual ~GeoFrame() = default;
  /// (longitude, latitude) in degrees (WGS84) of a local point (x, y, height z).
  virtual Vec2d lon_lat(const Vec3d& local) const = 0;
  /// The local (x, y) of a longitude/latitude at local height z.
  virtual Vec2d local_xy(const Vec2d& lon_lat, double z) const = 0;
  /// E.g. "mission.geodetic_origin 52.07 N, 4.30 E" or "proxy CRS EPSG:7415".
  virtual std::string description() const = 0;
};

/// From summary.json: results.proxy.georeference, else config.mission.geodetic_origin; nullptr if
/// the plan is not georeferenced. Throws InputError if the CRS is known but cannot be used.
std::unique_ptr<GeoFrame> geo_frame_of_summary(const nlohmann::json& summary);

}  // namespace reconplan::report
