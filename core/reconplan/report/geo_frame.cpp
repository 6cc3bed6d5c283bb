#include "reconplan/report/geo_frame.h"

#include <spdlog/fmt/fmt.h>

#include <ogr_spatialref.h>

#include "reconplan/mission/geodetic.h"
#include "reconplan/util/error.h"
#include "reconplan/util/json_integer.h"

namespace reconplan::report {
namespace {

class GeodeticOriginFrame final : public GeoFrame {
 public:
  explicit GeodeticOriginFrame(const GeodeticOrigin& origin) : converter_(origin) {}
  Vec2d lon_lat(const Vec3d& local) const override {
    const Geodetic g = converter_.to_geodetic(local);
    return {g.longitude_deg, g.latitude_deg};
  }
  Vec2d local_xy(const Vec2d& lon_lat, double z) const override {
    const Geodetic g{lon_lat.y(), lon_lat.x(), converter_.origin().height_m + z};
    return converter_.to_enu(g).head<2>();
  }
  std::string description() const override {
    const GeodeticOrigin& o = converter_.origin();
    return fmt::format("mission.geodetic_origin (lat {:.6f}, lon {:.6f}, h {:.2f} m)", o.latitude_deg,
                       o.longitude_deg, o.height_m);
  }

 private:
  EnuConverter converter_;
};

/// A projected CRS (grid metres): local = crs − origin; GDAL/PROJ to and from WGS84.
class CrsFrame final : public GeoFrame {
 public:
  CrsFrame(const OGRSpatialReference& crs, const Vec3d& origin, std::string name) : origin_(origin), name_(std::move(name)) {
    OGRSpatialReference wgs84;
    wgs84.importFromEPSG(4326);
    wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);  // x = longitude, y = latitude
    OGRSpatialReference source(crs);
    source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    // Only the horizontal part matters for the map (a compound CRS's vertical datum would need a
    // geoid grid that may be missing).
    if (source.IsCompound()) source.StripVertical();
    to_wgs84_.reset(OGRCreateCoordinateTransformation(&source, &wgs84));
    from_wgs84_.reset(OGRCreateCoordinateTransformation(&wgs84, &source));
    if (!to_wgs84_ || !from_wgs84_) {
      throw InputError("the proxy's reference system " + name_ + " cannot be transformed to WGS84 (PROJ): the report has no map");
    }
  }
  Vec2d lon_lat(const Vec3d& local) const override {
    double x = local.x() + origin_.x(), y = local.y() + origin_.y();
    if (!to_wgs84_->Transform(1, &x, &y)) throw InputError("PROJ could not transform a point of the plan to WGS84");
    return {x, y};
  }
  Vec2d local_xy(const Vec2d& lon_lat, double) const override {
    double x = lon_lat.x(), y = lon_lat.y();
    if (!from_wgs84_->Transform(1, &x, &y)) throw InputError("PROJ could not transform a point from WGS84");
    return {x - origin_.x(), y - origin_.y()};
  }
  std::string description() const override { return "the proxy's reference system " + name_; }

 private:
  struct Deleter {
    void operator()(OGRCoordinateTransformation* t) const { OGRCoordinateTransformation::DestroyCT(t); }
  };
  Vec3d origin_;
  std::string name_;
  std::unique_ptr<OGRCoordinateTransformation, Deleter> to_wgs84_, from_wgs84_;
};

std::unique_ptr<GeoFrame> crs_frame(const nlohmann::json& georeference) {
  const int epsg = json_integer_or<int>(georeference, "epsg", 0, "summary.json: georeference");
  const std::string wkt = georeference.value("wkt", std::string());
  OGRSpatialReference crs;
  std::string name;
  if (!wkt.empty() && crs.importFromWkt(wkt.c_str()) == OGRERR_NONE) {
    name = crs.GetName() ? crs.GetName() : "(WKT)";
  } else if (epsg != 0 && crs.importFromEPSG(epsg) == OGRERR_NONE) {
    name = "EPSG:" + std::to_string(epsg);
  } else if (const std::string given = georeference.value("crs_name", std::string());
             !given.empty() && crs.SetFromUserInput(given.c_str()) == OGRERR_NONE) {
    name = given;  // e.g. proxy.crs: "EPSG:2056+5728", a PROJ string, a CRS URL
  } else {
    return nullptr;
  }
  if (!crs.IsProjected() && !(crs.IsCompound() && crs.GetAttrNode("PROJCS"))) {
    return nullptr;  // a geographic CRS would need a local tangent plane; such proxies are not produced
  }
  Vec3d origin = Vec3d::Zero();
  if (georeference.contains("origin") && georeference["origin"].is_array() && georeference["origin"].size() == 3) {
    origin = {georeference["origin"][0].get<double>(), georeference["origin"][1].get<double>(),
              georeference["origin"][2].get<double>()};
  }
  return std::make_unique<CrsFrame>(crs, origin, name);
}

}  // namespace

std::unique_ptr<GeoFrame> geo_frame_of_summary(const nlohmann::json& summary) {
  // The mission writers' order: a georeferenced input wins over mission.geodetic_origin.
  const auto georeference_pointer = "/results/proxy/georeference"_json_pointer;
  if (summary.contains(georeference_pointer) && summary[georeference_pointer].value("known", false)) {
    if (auto frame = crs_frame(summary[georeference_pointer])) return frame;
  }
  const auto origin_pointer = "/config/mission/geodetic_origin"_json_pointer;
  if (summary.contains(origin_pointer) && summary[origin_pointer].is_object()) {
    const nlohmann::json& o = summary[origin_pointer];
    GeodeticOrigin origin;
    origin.latitude_deg = o.value("lat", 0.0);
    origin.longitude_deg = o.value("lon", 0.0);
    origin.height_m = o.value("h", 0.0);
    origin.check();
    return std::make_unique<GeodeticOriginFrame>(origin);
  }
  return nullptr;
}

}  // namespace reconplan::report
