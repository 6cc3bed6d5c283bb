#include "reconplan/proxy/area_of_interest.h"

#include <cmath>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>
#include <ogr_spatialref.h>

#include "reconplan/proxy/geofence.h"
#include "reconplan/util/error.h"

namespace reconplan::proxy {
namespace {

using nlohmann::json;

/// Collections nest (a FeatureCollection may hold a GeometryCollection of Polygons); no real file
/// nests deeper than this, and the bound keeps a crafted one from exhausting the stack.
constexpr int kMaxGeoJsonDepth = 32;

/// The outer rings of every polygon in a GeoJSON object, in file coordinates.
void collect_rings(const json& node, std::vector<std::vector<Vec2d>>& rings, const std::string& where, int depth = 0) {
  if (!node.is_object()) return;
  if (depth > kMaxGeoJsonDepth)
    throw InputError(where + ": collections nested deeper than " + std::to_string(kMaxGeoJsonDepth) + " levels");
  const auto type_member = node.find("type");
  const std::string type = type_member != node.end() && type_member->is_string() ? type_member->get<std::string>() : "";
  auto ring_of = [&](const json& coordinates) {
    std::vector<Vec2d> ring;
    for (const json& c : coordinates) {
      if (!c.is_array() || c.size() < 2 || !c[0].is_number() || !c[1].is_number())
        throw InputError(where + ": a polygon coordinate is not an array of numbers");
      ring.emplace_back(c[0].get<double>(), c[1].get<double>());
    }
    if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
    if (ring.size() < 3) throw InputError(where + ": a polygon ring has fewer than three distinct points");
    rings.push_back(std::move(ring));
  };
  if (type == "FeatureCollection") {
    for (const json& f : node.value("features", json::array())) collect_rings(f, rings, where, depth + 1);
  } else if (type == "Feature") {
    if (node.contains("geometry")) collect_rings(node["geometry"], rings, where, depth + 1);
  } else if (type == "GeometryCollection") {
    for (const json& g : node.value("geometries", json::array())) collect_rings(g, rings, where, depth + 1);
  } else if (type == "Polygon") {
    const json& c = node.value("coordinates", json::array());
    if (!c.is_array() || c.empty()) throw InputError(where + ": a Polygon without coordinates");
    ring_of(c[0]);
  } else if (type == "MultiPolygon") {
    for (const json& polygon : node.value("coordinates", json::array()))
      if (polygon.is_array() && !polygon.empty()) ring_of(polygon[0]);
  }
}

/// WGS84 longitude/latitude → the data's CRS (GDAL/PROJ), in place.
void lonlat_to_crs(std::vector<std::vector<Vec2d>>& rings, const Georeference& georeference, const std::string& where) {
  OGRSpatialReference wgs84, target;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);  // x = longitude, y = latitude
  const OGRErr err = georeference.epsg != 0 ? target.importFromEPSG(georeference.epsg)
                                            : target.importFromWkt(georeference.wkt.c_str());
  if (err != OGRERR_NONE)
    throw InputError(where + ": cannot set up the data's CRS (" + (georeference.epsg ? "EPSG:" + std::to_string(georeference.epsg) : georeference.wkt) +
                     ") to transform longitude/latitude into it");
  target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);  // x = easting, y = northing
  std::unique_ptr<OGRCoordinateTransformation> transform(OGRCreateCoordinateTransformation(&wgs84, &target));
  if (!transform) throw InputError(where + ": no transformation from WGS84 into the data's CRS");
  for (auto& ring : rings)
    for (Vec2d& p : ring) {
      double x = p.x(), y = p.y();
      if (!transform->Transform(1, &x, &y)) throw InputError(where + ": a longitude/latitude could not be transformed");
      p = Vec2d(x, y);
    }
}

}  // namespace

void AreaOfInterest::add(Polygon polygon, std::string label) {
  if (polygon.size() < 3) return;
  Eigen::AlignedBox2d box;
  for (const Vec2d& p : polygon) box.extend(p);
  bounds_.extend(box);
  boxes_.push_back(box);
  polygons_.push_back(std::move(polygon));
  if (!label.empty() && description_.empty()) description_ = std::move(label);
}

bool AreaOfInterest::contains(const Vec2d& xy) const {
  if (!bounds_.contains(xy)) return false;
  for (std::size_t k = 0; k < polygons_.size(); ++k)
    if (boxes_[k].contains(xy) && inside_polygon(polygons_[k], xy)) return true;
  return false;
}

double AreaOfInterest::area_m2() const {
  double total = 0.0;
  for (const Polygon& ring : polygons_) {
    double twice = 0.0;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Vec2d& a = ring[k];
      const Vec2d& b = ring[(k + 1) % ring.size()];
      twice += a.x() * b.y() - a.y() * b.x();
    }
    total += std::abs(0.5 * twice);
  }
  return total;
}

AreaOfInterest read_area_of_interest(const std::filesystem::path& path, const Georeference& georeference) {
  const std::string where = path.string();
  std::ifstream in(path);
  if (!in) throw InputError(where + ": cannot open the area of interest (proxy.area_of_interest)");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e400
    throw InputError(where + ": invalid JSON (" + e.what() + ")");
  }
  std::vector<std::vector<Vec2d>> rings;
  try {
    collect_rings(doc, rings, where);
  } catch (const json::exception& e) {  // a member of an unexpected type
    throw InputError(where + ": not the GeoJSON of an area of interest (" + e.what() + ")");
  }
  if (rings.empty()) throw InputError(where + ": no Polygon or MultiPolygon geometry; the area of interest needs one");
  bool lonlat = true;
  for (const auto& ring : rings)
    for (const Vec2d& p : ring) lonlat = lonlat && std::abs(p.x()) <= 180.0 && std::abs(p.y()) <= 90.0;
  const bool projected_data = georeference.origin.head<2>().cwiseAbs().maxCoeff() > 1000.0;
  std::string frame = "the input's coordinates";
  if (lonlat && projected_data) {
    if (!georeference.known())
      throw InputError(where + ": the polygon is in longitude/latitude but the input names no CRS to transform it "
                               "into; give the polygon in the input's coordinates");
    lonlat_to_crs(rings, georeference, where);
    frame = "WGS84 longitude/latitude";
  }
  AreaOfInterest area;
  for (auto& ring : rings) {
    for (Vec2d& p : ring) p -= georeference.origin.head<2>();
    area.add(std::move(ring));
  }
  area.set_description(where + " (" + std::to_string(area.size()) + " polygon(s), " + frame + ")");
  return area;
}

}  // namespace reconplan::proxy
