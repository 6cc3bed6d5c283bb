// The geodetic origin, the tangent-plane frame (mission.geodetic_origin), true headings and the
// vertical datum option. The frame of a georeferenced input is in crs_frame.cpp.
#include "reconplan/mission/geodetic.h"

#include <cctype>
#include <cmath>
#include <optional>
#include <regex>
#include <string>

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <fmt/format.h>

#include "reconplan/camera/view_pose.h"
#include "reconplan/mission/proj_support.h"
#include "reconplan/mission/vertical_datum.h"
#include "reconplan/util/error.h"
#include "reconplan/util/json_integer.h"

namespace reconplan {

void GeodeticOrigin::check() const {
  if (!std::isfinite(latitude_deg) || latitude_deg < -90.0 || latitude_deg > 90.0) {
    throw ConfigError("mission.geodetic_origin.lat must be in [-90, 90] degrees, got " + std::to_string(latitude_deg));
  }
  if (!std::isfinite(longitude_deg) || longitude_deg < -180.0 || longitude_deg > 180.0) {
    throw ConfigError("mission.geodetic_origin.lon must be in [-180, 180] degrees, got " + std::to_string(longitude_deg));
  }
  if (!std::isfinite(height_m) || height_m < kMinHeightM || height_m > kMaxHeightM) {
    throw ConfigError(fmt::format("mission.geodetic_origin.h must be in [{:.0f}, {:.0f}] m, got {}", kMinHeightM,
                                  kMaxHeightM, height_m));
  }
}

struct EnuConverter::Impl {
  GeographicLib::LocalCartesian local;
};

EnuConverter::EnuConverter(const GeodeticOrigin& origin) : origin_(origin) {
  origin.check();
  impl_ = std::make_unique<Impl>(Impl{GeographicLib::LocalCartesian(origin.latitude_deg, origin.longitude_deg, origin.height_m)});
}

EnuConverter::~EnuConverter() = default;

Geodetic EnuConverter::to_geodetic(const Vec3d& enu) const {
  Geodetic g;
  impl_->local.Reverse(enu.x(), enu.y(), enu.z(), g.latitude_deg, g.longitude_deg, g.height_m);
  return g;
}

Vec3d EnuConverter::to_enu(const Geodetic& g) const {
  Vec3d enu;
  impl_->local.Forward(g.latitude_deg, g.longitude_deg, g.height_m, enu.x(), enu.y(), enu.z());
  return enu;
}

void check_vertical_datum(const std::string& vertical_datum) { (void)vertical_datum_definition(vertical_datum); }

std::optional<std::string> vertical_datum_definition(const std::string& vertical_datum) {
  static const std::regex epsg(R"(^EPSG:\d+$)", std::regex::icase);
  if (vertical_datum == "auto" || vertical_datum == "ellipsoidal") return std::nullopt;
  if (vertical_datum == "egm96") return "EPSG:5773";
  if (vertical_datum == "egm2008") return "EPSG:3855";
  if (std::regex_match(vertical_datum, epsg)) return vertical_datum;
  throw ConfigError("mission.vertical_datum: '" + vertical_datum +
                    "' is not a vertical datum; use auto, ellipsoidal, egm96, egm2008 or EPSG:<code of a vertical "
                    "CRS> (e.g. EPSG:5709 for NAP height)");
}

proj::PjPtr vertical_crs(const proj::Context& ctx, const std::string& definition) {
  proj::PjPtr crs = proj::create(ctx, definition, "mission.vertical_datum");
  if (proj_get_type(crs.get()) != PJ_TYPE_VERTICAL_CRS) {
    throw ConfigError("mission.vertical_datum: " + definition + " (" + proj::name_of(crs.get()) +
                      ") is not a vertical CRS; use e.g. EPSG:5773 (EGM96 height) or EPSG:5709 (NAP height)");
  }
  return crs;
}

double GeodeticFrame::true_heading_deg(const Vec3d& local, double yaw_deg) const {
  constexpr double kHalfBase = 0.5;  // metres: curvature terms stay far below 1e-6 degrees
  const double yaw = yaw_deg * M_PI / 180.0;
  const Vec3d along(std::sin(yaw), std::cos(yaw), 0.0);
  const Geodetic a = to_geodetic(local - kHalfBase * along), b = to_geodetic(local + kHalfBase * along);
  double distance = 0, azimuth_a = 0, azimuth_b = 0;
  GeographicLib::Geodesic::WGS84().Inverse(a.latitude_deg, a.longitude_deg, b.latitude_deg, b.longitude_deg, distance,
                                           azimuth_a, azimuth_b);
  // The azimuth at the midpoint: halfway between those at both ends (they differ by ~1e-7°).
  const double heading = azimuth_a + 0.5 * std::remainder(azimuth_b - azimuth_a, 360.0);
  return wrap_yaw_deg(heading);
}

namespace {

/// A tangent plane at the origin; heights ellipsoidal; orthometric through a geoid grid.
class TangentPlaneFrame final : public GeodeticFrame {
 public:
  TangentPlaneFrame(const GeodeticOrigin& origin, const std::string& vertical_datum)
      : given_origin_(origin), vertical_datum_(vertical_datum) {
    origin.check();
    const std::optional<std::string> datum = vertical_datum_definition(vertical_datum);
    const proj::PjPtr vertical = vertical_crs(ctx_, datum.value_or("EPSG:5773"));
    const proj::PjPtr geographic_2d = proj::create(ctx_, "EPSG:4326", "WGS 84");
    const proj::PjPtr wgs84_3d = proj::create(ctx_, "EPSG:4979", "WGS 84 (3D)");
    const proj::PjPtr target = proj::compound(ctx_, geographic_2d.get(), vertical.get());
    to_orthometric_ = proj::choose_operation(ctx_, wgs84_3d.get(), target.get(), origin.longitude_deg,
                                             origin.latitude_deg, origin.height_m);
    orthometric_datum_ = proj::name_of(vertical.get());
    if (to_orthometric_.ballpark) {
      const std::string missing =
          proj::missing_grids(ctx_, wgs84_3d.get(), target.get(), origin.longitude_deg, origin.latitude_deg);
      throw ConfigError(fmt::format("mission: heights in {} need a geoid grid that is not installed{}; {}; or set "
                                    "mission.vertical_datum to ellipsoidal or egm96",
                                    orthometric_datum_, missing.empty() ? "" : " (" + missing + ")",
                                    proj::grid_install_hint()));
    }
    GeodeticOrigin ellipsoidal = origin;
    if (datum) {  // origin.h is in the vertical datum: its ellipsoidal height
      double lon = origin.longitude_deg, lat = origin.latitude_deg, h = origin.height_m;
      to_orthometric_.transform(lon, lat, h, PJ_INV);
      ellipsoidal.height_m = h;
    }
    enu_.emplace(ellipsoidal);
  }

  Geodetic to_geodetic(const Vec3d& local) const override { return enu_->to_geodetic(local); }

  double orthometric_height(const Vec3d& local) const override {
    const Geodetic g = to_geodetic(local);
    double lon = g.longitude_deg, lat = g.latitude_deg, h = g.height_m;
    to_orthometric_.transform(lon, lat, h);
    return h;
  }

  nlohmann::json to_json() const override {
    const GeodeticOrigin& o = enu_->origin();
    return {{"format", "reconplan-georeference"},
            {"version", 1},
            {"kind", "tangent_plane"},
            {"local_frame", "east, north, up of the tangent plane at the origin (GeographicLib LocalCartesian); "
                            "local (0, 0, 0) is the origin"},
            {"geodetic_origin", {{"lat", given_origin_.latitude_deg}, {"lon", given_origin_.longitude_deg},
                                 {"h", given_origin_.height_m}}},
            {"vertical_datum_option", vertical_datum_},
            {"origin",
             {{"local", {0.0, 0.0, 0.0}},
              {"crs", nullptr},
              {"wgs84", {{"lat", o.latitude_deg}, {"lon", o.longitude_deg}, {"h", o.height_m}}},
              {"orthometric_height_m", orthometric_height(Vec3d::Zero())}}},
            {"datums",
             {{"latitude_longitude", "WGS 84 (EPSG:4979)"},
              {"ellipsoidal_height", "WGS 84 ellipsoid"},
              {"orthometric_height", orthometric_datum_},
              {"orthometric_transformation", to_orthometric_.name}}},
            {"ellipsoidal_heights_available", true},
            {"warnings", warnings_}};
  }

 private:
  proj::Context ctx_;
  GeodeticOrigin given_origin_;
  std::string vertical_datum_;
  std::optional<EnuConverter> enu_;
  proj::Operation to_orthometric_;
};

}  // namespace

std::unique_ptr<GeodeticFrame> make_tangent_plane_frame(const GeodeticOrigin& origin, const std::string& vertical_datum) {
  return std::make_unique<TangentPlaneFrame>(origin, vertical_datum);
}

std::unique_ptr<GeodeticFrame> frame_from_json(const nlohmann::json& j, const std::string& source) {
  try {
    const std::string kind = j.at("kind").get<std::string>();
    const std::string datum = j.value("vertical_datum_option", std::string("auto"));
    if (kind == "tangent_plane") {
      const auto& o = j.at("geodetic_origin");
      return make_tangent_plane_frame(
          GeodeticOrigin{o.at("lat").get<double>(), o.at("lon").get<double>(), o.at("h").get<double>()}, datum);
    }
    if (kind == "crs") {
      proxy::Georeference g;
      g.crs_name = j.at("crs").at("definition").get<std::string>();
      g.epsg = json_integer_or<int>(j.at("crs"), "epsg", 0, source + ": crs");
      const auto& o = j.at("origin").at("crs");
      g.origin = Vec3d(o.at(0).get<double>(), o.at(1).get<double>(), o.at(2).get<double>());
      return make_crs_frame(g, datum);
    }
    throw InputError(source + ": unknown kind '" + kind + "' (tangent_plane or crs)");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": missing or malformed field: " + e.what());
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    // The origin's and the datum's checks speak of the config keys that normally carry them
    // (mission.geodetic_origin, mission.vertical_datum), and PROJ fails at an origin no plan has;
    // here the values came from the file.
    throw InputError(source + ": a value the plan cannot have written: " + e.what());
  }
}

}  // namespace reconplan
