#pragma once
// The area of interest (issue 16): where planning samples and puts its initial views. Obstacles
// come from everywhere (the airspace sees the whole input). Either polygons read from a GeoJSON
// file (in the input's CRS, or longitude/latitude in WGS84, transformed with PROJ through GDAL's
// OGR) or a buffer around the target objects (CityJSON: their footprints' boxes grown by
// proxy.target_buffer_m), so that scattered buildings are covered without the empty land between
// them.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "reconplan/geometry/types.h"
#include "reconplan/proxy/georeference.h"

namespace reconplan::proxy {

class AreaOfInterest {
 public:
  using Polygon = std::vector<Vec2d>;  ///< a simple ring in local coordinates, not closed

  void add(Polygon polygon, std::string label = {});
  bool empty() const { return polygons_.empty(); }
  std::size_t size() const { return polygons_.size(); }
  /// Inside any polygon (even-odd rule per polygon; a polygon's holes are not kept).
  bool contains(const Vec2d& xy) const;
  Eigen::AlignedBox2d bounds() const { return bounds_; }
  double area_m2() const;  ///< sum of the polygons' areas (overlaps counted twice)
  const std::string& description() const { return description_; }
  void set_description(std::string d) { description_ = std::move(d); }

 private:
  std::vector<Polygon> polygons_;
  std::vector<Eigen::AlignedBox2d> boxes_;
  Eigen::AlignedBox2d bounds_;
  std::string description_;
};

/// Reads the outer rings of the Polygon / MultiPolygon geometries of a GeoJSON file (a
/// FeatureCollection, a Feature or a bare geometry). Coordinates are in the input's CRS, unless
/// every one of them is a valid longitude/latitude while the data is far from (0, 0) in a known
/// CRS: then they are WGS84 (as RFC 7946 says GeoJSON is) and are transformed into the data's CRS.
/// Shifted into the local frame with `georeference.origin`. Throws InputError naming the file and
/// the problem (no polygon, longitude/latitude for data without a known CRS, ...).
AreaOfInterest read_area_of_interest(const std::filesystem::path& path, const Georeference& georeference);

}  // namespace reconplan::proxy
