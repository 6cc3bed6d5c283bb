// The frame of a georeferenced input: local = CRS − origin, converted through PROJ (geodetic.h).
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <proj_experimental.h>
#include <spdlog/spdlog.h>

#include "reconplan/mission/geodetic.h"
#include "reconplan/mission/proj_support.h"
#include "reconplan/mission/vertical_datum.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

/// Accuracy (metres, as PROJ states it) from which the horizontal transformation is worth a warning.
constexpr double kWarnAccuracyM = 0.1;

nlohmann::json accuracy_json(double accuracy_m) { return accuracy_m < 0 ? nlohmann::json(nullptr) : nlohmann::json(accuracy_m); }

class CrsFrame final : public GeodeticFrame {
 public:
  CrsFrame(const proxy::Georeference& georeference, const std::string& vertical_datum)
      : georeference_(georeference), vertical_datum_(vertical_datum) {
    const std::string definition = georeference.definition();
    crs_ = proj::create(ctx_, definition, "the input's reference system");
    const double x = georeference.origin.x(), y = georeference.origin.y(), z = georeference.origin.z();

    // The source CRS with heights: the input's compound CRS, or its horizontal CRS with the
    // heights mission.vertical_datum says (EGM96 by default).
    proj::PjPtr source, horizontal;
    PJ_TYPE type = proj_get_type(crs_.get());
    if (type == PJ_TYPE_BOUND_CRS) {
      const proj::PjPtr base(proj_get_source_crs(ctx_.get(), crs_.get()));
      type = base ? proj_get_type(base.get()) : type;
    }
    if (type == PJ_TYPE_COMPOUND_CRS) {
      horizontal.reset(proj_crs_get_sub_crs(ctx_.get(), crs_.get(), 0));
      const proj::PjPtr vertical(proj_crs_get_sub_crs(ctx_.get(), crs_.get(), 1));
      orthometric_datum_ = proj::name_of(vertical.get());
      heights_from_ = "the input's CRS";
      heights_are_orthometric_ = true;
      source.reset(proj_clone(ctx_.get(), crs_.get()));
      if (vertical_datum != "auto") {
        warnings_.push_back(fmt::format("mission.vertical_datum ({}) is ignored: the input's CRS {} has its own "
                                        "vertical datum ({})",
                                        vertical_datum, proj::name_of(crs_.get()), orthometric_datum_));
      }
    } else if (type == PJ_TYPE_PROJECTED_CRS) {
      horizontal.reset(proj_clone(ctx_.get(), crs_.get()));
      const proj::PjPtr cs(proj_crs_get_coordinate_system(ctx_.get(), crs_.get()));
      if (cs && proj_cs_get_axis_count(ctx_.get(), cs.get()) == 3) {
        source.reset(proj_clone(ctx_.get(), crs_.get()));
        heights_from_ = "the input's CRS (ellipsoidal heights)";
      } else {
        std::string datum = vertical_datum;
        if (datum == "auto") {
          datum = "egm96";
          warnings_.push_back(fmt::format(
              "the input's CRS {} has no vertical datum: its heights are taken as EGM96 heights (above mean sea "
              "level); if they are ellipsoidal or in a national datum set mission.vertical_datum to ellipsoidal, "
              "egm2008 or EPSG:<code> (absolute heights would be off by the difference, tens of metres)",
              proj::name_of(crs_.get())));
          heights_from_ = "default of mission.vertical_datum (auto: EGM96)";
        } else {
          heights_from_ = "mission.vertical_datum: " + datum;
        }
        if (const auto vertical_definition = vertical_datum_definition(datum)) {
          const proj::PjPtr vertical = vertical_crs(ctx_, *vertical_definition);
          orthometric_datum_ = proj::name_of(vertical.get());
          heights_are_orthometric_ = true;
          source = proj::compound(ctx_, crs_.get(), vertical.get());
        } else {
          source.reset(proj_crs_promote_to_3D(ctx_.get(), nullptr, crs_.get()));
          if (!source) throw InputError("PROJ cannot add ellipsoidal heights to " + proj::name_of(crs_.get()));
        }
      }
    } else if (type == PJ_TYPE_GEOGRAPHIC_2D_CRS || type == PJ_TYPE_GEOGRAPHIC_3D_CRS) {
      throw InputError(fmt::format("the input's CRS {} is geographic (degrees); the planner needs metres: reproject "
                                   "the input to a projected CRS, e.g. UTM (EPSG:326<zone> / EPSG:327<zone>)",
                                   proj::name_of(crs_.get())));
    } else {
      throw InputError(fmt::format("the input's CRS {} is not a projected or compound CRS; give a projected CRS in "
                                   "metres (e.g. EPSG:32631) or a compound one (e.g. EPSG:7415)",
                                   proj::name_of(crs_.get())));
    }

    if (!horizontal || !source) {
      throw InputError("PROJ cannot split the input's CRS " + proj::name_of(crs_.get()) +
                       " into its horizontal and vertical parts; give it as an EPSG code (proxy.crs)");
    }
    const proj::PjPtr wgs84_3d = proj::create(ctx_, "EPSG:4979", "WGS 84 (3D)");
    const proj::PjPtr wgs84_2d = proj::create(ctx_, "EPSG:4326", "WGS 84");

    // Latitude and longitude: a ballpark horizontal transformation (no datum shift known) would
    // put every waypoint metres to hundreds of metres off. Refuse it.
    horizontal_op_ = proj::choose_operation(ctx_, horizontal.get(), wgs84_2d.get(), x, y, 0.0);
    const proj::Operation& horizontal_op = horizontal_op_;
    double lon = x, lat = y, unused = 0.0;
    horizontal_op.transform(lon, lat, unused);
    const std::string better = proj::missing_grids(ctx_, horizontal.get(), wgs84_2d.get(), lon, lat);
    if (horizontal_op.ballpark) {
      throw InputError(fmt::format("PROJ knows only a ballpark transformation from {} to WGS 84 ('{}'): latitudes "
                                   "and longitudes would be metres off{}; {}",
                                   proj::name_of(horizontal.get()), horizontal_op.name,
                                   better.empty() ? "" : " (" + better + ")", proj::grid_install_hint()));
    }
    horizontal_accuracy_m_ = horizontal_op.accuracy_m;
    if (horizontal_op.accuracy_m < 0 || horizontal_op.accuracy_m > kWarnAccuracyM) {
      warnings_.push_back(fmt::format(
          "latitude/longitude: PROJ transforms {} to WGS 84 with '{}', accuracy {} as PROJ states it{}",
          proj::name_of(horizontal.get()), horizontal_op.name,
          horizontal_op.accuracy_m < 0 ? std::string("unknown") : fmt::format("{} m", horizontal_op.accuracy_m),
          better.empty() ? "" : "; more accurate: " + better + " (" + proj::grid_install_hint() + ")"));
    }

    to_wgs84_ = proj::choose_operation(ctx_, source.get(), wgs84_3d.get(), x, y, z);
    if (to_wgs84_.ballpark) {
      // Without the vertical grid PROJ may also fall back to a ballpark horizontal step in 3D
      // (EPSG:2056+5728): latitude and longitude then come from the horizontal operation alone.
      const std::string missing = proj::missing_grids(ctx_, source.get(), wgs84_3d.get(), lon, lat);
      ellipsoidal_unavailable_ = fmt::format(
          "PROJ has no exact transformation from {} to WGS 84 ellipsoidal heights (only '{}', which takes them "
          "as ellipsoidal: tens of metres off){}; {}",
          orthometric_datum_, to_wgs84_.name, missing.empty() ? "" : ": " + missing, proj::grid_install_hint());
    }
    if (!heights_are_orthometric_) {
      // Ellipsoidal heights: orthometric ones (for KML and QGC's home) are EGM96.
      const proj::PjPtr egm96 = vertical_crs(ctx_, "EPSG:5773");
      const proj::PjPtr target = proj::compound(ctx_, wgs84_2d.get(), egm96.get());
      double h = z;
      double lon3 = x, lat3 = y;
      to_wgs84_.transform(lon3, lat3, h);
      to_geoid_ = proj::choose_operation(ctx_, wgs84_3d.get(), target.get(), lon3, lat3, h);
      orthometric_datum_ = proj::name_of(egm96.get());
      if (to_geoid_.ballpark) {
        throw InputError("EGM96 heights need the grid egm96_15.gtx (Debian package proj-data: apt-get install "
                         "proj-data); " + proj::grid_install_hint());
      }
    }
  }

  Geodetic to_geodetic(const Vec3d& local) const override {
    double x = local.x() + georeference_.origin.x(), y = local.y() + georeference_.origin.y(),
           z = local.z() + georeference_.origin.z();
    if (!has_ellipsoidal_heights()) {
      horizontal_op_.transform(x, y, z);
      return {y, x, std::numeric_limits<double>::quiet_NaN()};
    }
    to_wgs84_.transform(x, y, z);
    return {y, x, z};
  }

  double orthometric_height(const Vec3d& local) const override {
    if (heights_are_orthometric_) return local.z() + georeference_.origin.z();  // the CRS's own heights
    const Geodetic g = to_geodetic(local);
    double lon = g.longitude_deg, lat = g.latitude_deg, h = g.height_m;
    to_geoid_.transform(lon, lat, h);
    return h;
  }

  nlohmann::json to_json() const override {
    const Geodetic o = to_geodetic(Vec3d::Zero());
    const Vec3d& c = georeference_.origin;
    nlohmann::json wgs84{{"lat", o.latitude_deg}, {"lon", o.longitude_deg},
                         {"h", has_ellipsoidal_heights() ? nlohmann::json(o.height_m) : nlohmann::json(nullptr)}};
    return {{"format", "reconplan-georeference"},
            {"version", 1},
            {"kind", "crs"},
            {"local_frame", "x = easting, y = northing, z = height of the CRS (grid axes, not true north); "
                            "CRS coordinates = local + origin.crs"},
            {"crs",
             {{"definition", georeference_.definition()},
              {"name", proj::name_of(crs_.get())},
              {"epsg", georeference_.epsg},
              {"as_written", georeference_.crs_name}}},
            {"vertical_datum_option", vertical_datum_},
            {"origin",
             {{"local", {0.0, 0.0, 0.0}},
              {"crs", {c.x(), c.y(), c.z()}},
              {"wgs84", std::move(wgs84)},
              {"orthometric_height_m", orthometric_height(Vec3d::Zero())}}},
            {"datums",
             {{"latitude_longitude", "WGS 84 (EPSG:4979)"},
              {"ellipsoidal_height", has_ellipsoidal_heights() ? nlohmann::json("WGS 84 ellipsoid") : nlohmann::json(nullptr)},
              {"orthometric_height", orthometric_datum_},
              {"input_heights", heights_are_orthometric_ ? orthometric_datum_ : std::string("ellipsoidal")},
              {"input_heights_from", heights_from_}}},
            {"transformation",
             {{"to_wgs84", to_wgs84_.name},
              {"horizontal_to_wgs84", horizontal_op_.name},
              {"latitude_longitude_from", has_ellipsoidal_heights() ? "to_wgs84" : "horizontal_to_wgs84"},
              {"to_wgs84_ballpark", to_wgs84_.ballpark},
              {"horizontal_accuracy_m", accuracy_json(horizontal_accuracy_m_)},
              {"to_orthometric", heights_are_orthometric_ ? std::string("none (the CRS's own heights)") : to_geoid_.name}}},
            {"ellipsoidal_heights_available", has_ellipsoidal_heights()},
            {"ellipsoidal_heights_unavailable_because", ellipsoidal_unavailable_},
            {"warnings", warnings_}};
  }

 private:
  proj::Context ctx_;
  proxy::Georeference georeference_;
  std::string vertical_datum_;
  proj::PjPtr crs_;
  proj::Operation horizontal_op_;  ///< horizontal CRS → EPSG:4326, for lat/lon without ellipsoidal heights
  proj::Operation to_wgs84_;       ///< source CRS (with heights) → EPSG:4979
  proj::Operation to_geoid_;  ///< EPSG:4979 → WGS 84 + EGM96 height, for ellipsoidal inputs
  bool heights_are_orthometric_ = false;
  std::string heights_from_;
  double horizontal_accuracy_m_ = -1;
};

}  // namespace

std::unique_ptr<GeodeticFrame> make_crs_frame(const proxy::Georeference& georeference, const std::string& vertical_datum) {
  check_vertical_datum(vertical_datum);
  if (!georeference.known()) throw InputError("the input has no reference system (CRS)");
  return std::make_unique<CrsFrame>(georeference, vertical_datum);
}

}  // namespace reconplan
