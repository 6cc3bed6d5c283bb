#include "reconplan/mission/mission_options.h"

#include <algorithm>

#include "reconplan/config/option_schema.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// The scalar keys; formats (a list) and geodetic_origin (a map) are read in from_config.
const OptionSchema<MissionOptions>& mission_option_schema() {
  static const OptionSchema<MissionOptions> schema = [] {
    using O = MissionOptions;
    using Flavours = std::vector<std::string>;
    OptionSchema<O> s;
    s.field("flavour", &O::flavours,
            std::vector<std::pair<std::string, Flavours>>{
                {"px4", {"px4"}}, {"ardupilot", {"ardupilot"}}, {"both", {"px4", "ardupilot"}}})
        .describe("QGroundControl plan flavour");
    s.field("colmap_image_extension", &O::colmap_image_extension)
        .one_of({".jpg", ".JPG", ".jpeg", ".JPEG", ".png", ".PNG", ".tif", ".TIF", ".tiff", ".TIFF", ".dng", ".DNG"})
        .describe("extension of the photo files named in colmap/images.txt (view_NNNNN<extension>)");
    s.field("vertical_datum", &O::vertical_datum)
        .describe("heights of an input whose CRS has no vertical datum (and of geodetic_origin.h): auto (EGM96 for a "
                  "CRS, ellipsoidal for geodetic_origin), ellipsoidal, egm96, egm2008 or EPSG:<vertical CRS code>");
    s.rule("vertical_datum", [](const O& o) {
      try {
        check_vertical_datum(o.vertical_datum);
      } catch (const ConfigError& e) {
        return std::string(e.what());
      }
      return std::string();
    });
    return s;
  }();
  return schema;
}

}  // namespace

const std::vector<std::string>& MissionOptions::all_formats() {
  static const std::vector<std::string> formats{"views_csv", "views_json", "trajectory_csv", "trajectory_json",
                                                "qgc",       "kml",        "geojson",        "litchi",
                                                "colmap"};
  return formats;
}

bool MissionOptions::needs_geodetic(const std::string& format) {
  return format == "qgc" || format == "kml" || format == "geojson" || format == "litchi";
}

bool MissionOptions::wants(const std::string& format) const {
  return std::find(formats.begin(), formats.end(), format) != formats.end();
}

void MissionOptions::check() const {
  for (const auto& f : formats) {
    if (std::find(all_formats().begin(), all_formats().end(), f) == all_formats().end()) {
      std::string hint = nearest_match(f, all_formats());
      throw ConfigError("mission.formats: unknown format '" + f + "'" +
                        (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; valid: " + join(all_formats()));
    }
  }
  for (const auto& f : flavours) {
    if (f != "px4" && f != "ardupilot") throw ConfigError("mission.flavour: unknown flavour '" + f + "' (px4, ardupilot, both)");
  }
  if (geodetic_origin) geodetic_origin->check();
  check_vertical_datum(vertical_datum);
}

ParameterSchema MissionOptions::schema() { return mission_option_schema().schema(); }

MissionOptions MissionOptions::from_config(const ConfigNode& section) {
  MissionOptions o = mission_option_schema().bind(section, "mission", {"geodetic_origin", "formats"});
  if (!section.is_map()) return o;

  if (const ConfigNode* formats = section.find("formats")) {
    if (formats->is_scalar() && formats->text() == "all") {
      o.formats = all_formats();
    } else if (formats->is_sequence()) {
      o.formats.clear();
      for (const ConfigNode& item : formats->items()) {
        const std::string& name = item.as_string();
        if (std::find(all_formats().begin(), all_formats().end(), name) == all_formats().end()) {
          const std::string hint = nearest_match(name, all_formats());
          throw ConfigError(item.location().str() + ": mission.formats: unknown format '" + name + "'" +
                            (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; valid: " + join(all_formats()));
        }
        o.formats.push_back(name);
      }
    } else {
      throw ConfigError(formats->location().str() + ": mission.formats must be 'all' or a list of: " + join(all_formats()));
    }
  }
  if (const ConfigNode* origin = section.find("geodetic_origin")) {
    if (!origin->is_null()) {
      if (!origin->is_map()) {
        throw ConfigError(origin->location().str() + ": mission.geodetic_origin must be a map {lat, lon, h}");
      }
      ParameterSchema os;
      os.required("lat", ParamType::Real).range(-90, 90).with_unit("deg").describe("latitude of ENU (0,0,0)");
      os.required("lon", ParamType::Real).range(-180, 180).with_unit("deg").describe("longitude of ENU (0,0,0)");
      os.real("h", 0.0).range(GeodeticOrigin::kMinHeightM, GeodeticOrigin::kMaxHeightM).with_unit("m").describe("height of local z = 0: ellipsoidal, or in mission.vertical_datum when set");
      const ParameterSet op = bind_parameters(os, *origin, "mission.geodetic_origin");
      o.geodetic_origin = GeodeticOrigin{op.get_real("lat"), op.get_real("lon"), op.get_real("h")};
    }
  }
  o.check();
  return o;
}

}  // namespace reconplan
