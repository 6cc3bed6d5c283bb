#pragma once
// The `mission` config section:
//   mission:
//     geodetic_origin: {lat: 47.37, lon: 8.54, h: 410}   # local (0,0,0) of an input without CRS
//     vertical_datum: auto  # heights of an input whose CRS has none: auto (EGM96, with a warning),
//                           #   ellipsoidal, egm96, egm2008 or EPSG:<vertical CRS>; see geodetic.h
//     formats: all        # or a list of: views_csv views_json trajectory_csv trajectory_json
//                         #   qgc kml geojson litchi colmap
//     flavour: px4        # QGroundControl plans for px4, ardupilot or both
//     colmap_image_extension: .jpg   # photo file names in colmap/images.txt (DJI: .JPG)
// qgc, kml, geojson and litchi need latitude/longitude: a georeferenced input (its CRS, through
// PROJ) or, without a CRS, geodetic_origin (a tangent plane); without either they are skipped
// with a warning. Heights per format: docs/conventions.md.
#include <optional>
#include <string>
#include <vector>

#include "reconplan/config/config_node.h"
#include "reconplan/config/parameters.h"
#include "reconplan/mission/geodetic.h"

namespace reconplan {

struct MissionOptions {
  std::optional<GeodeticOrigin> geodetic_origin;
  std::string vertical_datum = "auto";  ///< see check_vertical_datum (geodetic.h)
  std::vector<std::string> formats = all_formats();
  std::vector<std::string> flavours = {"px4"};  ///< "px4" and/or "ardupilot"
  /// colmap/images.txt names photo k view_NNNNN<extension>: match the camera's files.
  std::string colmap_image_extension = ".jpg";

  static const std::vector<std::string>& all_formats();
  /// Formats that need latitude and longitude.
  static bool needs_geodetic(const std::string& format);
  bool wants(const std::string& format) const;

  /// Throws ConfigError naming the bad field.
  void check() const;
  /// The scalar keys (formats and geodetic_origin are read separately).
  static ParameterSchema schema();
  /// Binds the `mission` section (null: defaults); errors carry file:line:col.
  static MissionOptions from_config(const ConfigNode& section);
};

}  // namespace reconplan
