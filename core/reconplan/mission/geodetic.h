#pragma once
// Where the local planning frame lies on Earth, for the mission writers.
//
// The planner works in local metres. Two kinds of frame (GeodeticFrame):
//   * a georeferenced input (CityJSON referenceSystem, GeoTIFF CRS, proxy.crs): local = CRS − origin,
//     x = easting, y = northing, z = the CRS's height. Every position goes local → CRS → WGS 84
//     (EPSG:4979) through PROJ in double precision (make_crs_frame);
//   * a lat/lon origin without a CRS (mission.geodetic_origin): a tangent plane (local east, north,
//     up at the origin; GeographicLib LocalCartesian) (make_tangent_plane_frame).
// Heights: ellipsoidal (WGS 84) and orthometric ("above sea level" in the frame's vertical datum:
// the input's vertical CRS, else mission.vertical_datum, else EGM96). Headings: the true bearing of
// a local yaw at each point (the grid convergence of a projection, the tangent plane's tilt).
// Missing grids are never papered over: a transformation PROJ can only do "ballpark" is detected
// and the heights that would need it are reported unavailable (with the grid to install).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/geometry/types.h"
#include "reconplan/proxy/georeference.h"

namespace reconplan {

struct GeodeticOrigin {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  ///< height of local z = 0: ellipsoidal, or in mission.vertical_datum when set

  /// The heights a survey's origin can have: from below the deepest ocean floor (the geoid lies
  /// up to 106 m under the ellipsoid) to the edge of space. Beyond them a metre of the plan is
  /// no longer a metre on the map (and the report's graticule had no extent to draw).
  static constexpr double kMinHeightM = -12'000.0;
  static constexpr double kMaxHeightM = 100'000.0;

  /// Throws ConfigError naming the bad field (latitude outside [-90, 90], longitude outside
  /// [-180, 180], height outside [kMinHeightM, kMaxHeightM], non-finite values).
  void check() const;
};

struct Geodetic {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  ///< ellipsoidal (WGS 84)
};

/// Local east-north-up about a geodetic origin (GeographicLib LocalCartesian): the exact tangent
/// plane, heights ellipsoidal.
class EnuConverter {
 public:
  explicit EnuConverter(const GeodeticOrigin& origin);
  ~EnuConverter();
  EnuConverter(const EnuConverter&) = delete;
  EnuConverter& operator=(const EnuConverter&) = delete;

  Geodetic to_geodetic(const Vec3d& enu) const;
  Vec3d to_enu(const Geodetic& geodetic) const;
  const GeodeticOrigin& origin() const { return origin_; }

 private:
  struct Impl;
  GeodeticOrigin origin_;
  std::unique_ptr<Impl> impl_;
};

/// `mission.vertical_datum`: what the heights of an input without a vertical CRS mean.
///   auto         EGM96 for a horizontal-only CRS (with a warning); ellipsoidal for geodetic_origin.h
///   ellipsoidal  heights above the CRS's ellipsoid
///   egm96        EGM96 height (EPSG:5773; egm96_15.gtx, Debian proj-data)
///   egm2008      EGM2008 height (EPSG:3855; needs egm08_25.gtx, not in Debian proj-data)
///   EPSG:<code>  any vertical CRS (e.g. EPSG:5709 NAP height, EPSG:5728 LN02)
/// Throws ConfigError for anything else.
void check_vertical_datum(const std::string& vertical_datum);

class GeodeticFrame {
 public:
  virtual ~GeodeticFrame() = default;

  /// WGS 84 latitude, longitude and ellipsoidal height (EPSG:4979). height_m is NaN where
  /// has_ellipsoidal_heights() is false.
  virtual Geodetic to_geodetic(const Vec3d& local) const = 0;
  /// Height above the frame's vertical datum (orthometric_datum()), metres.
  virtual double orthometric_height(const Vec3d& local) const = 0;

  /// True bearing at `local` (degrees clockwise from true north, [0, 360)) of the horizontal
  /// direction `yaw_deg` (degrees clockwise from the local +y axis): the geodesic azimuth between
  /// two points 0.5 m either side along that direction.
  double true_heading_deg(const Vec3d& local, double yaw_deg) const;

  bool has_ellipsoidal_heights() const { return ellipsoidal_unavailable_.empty(); }
  /// Why ellipsoidal heights are not available (the missing grid and where to put it); empty if they are.
  const std::string& ellipsoidal_unavailable() const { return ellipsoidal_unavailable_; }
  /// Name of the datum of orthometric_height(), e.g. "NAP height", "EGM96 height".
  const std::string& orthometric_datum() const { return orthometric_datum_; }
  /// What a user should know (assumed datums, coarse transformations); logged as warnings.
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// The frame for georeference.json and summary.json: kind, CRS, origin (local, CRS, WGS 84),
  /// datums, transformation and its accuracy. Enough to rebuild the frame (frame_from_json).
  virtual nlohmann::json to_json() const = 0;

 protected:
  std::string ellipsoidal_unavailable_;
  std::string orthometric_datum_;
  std::vector<std::string> warnings_;
};

/// The tangent plane about `origin`. `vertical_datum` (see check_vertical_datum) says what
/// origin.height_m and orthometric heights refer to; auto and ellipsoidal: origin.height_m is
/// ellipsoidal and orthometric heights are EGM96. Throws ConfigError for a bad origin or datum.
std::unique_ptr<GeodeticFrame> make_tangent_plane_frame(const GeodeticOrigin& origin, const std::string& vertical_datum);

/// The frame of a georeferenced input. `vertical_datum` applies only to a CRS without heights.
/// Throws InputError when PROJ does not know the CRS or offers only a ballpark horizontal
/// transformation to WGS 84 (lat/lon would be metres off), naming what to install.
std::unique_ptr<GeodeticFrame> make_crs_frame(const proxy::Georeference& georeference, const std::string& vertical_datum);

/// Rebuilds a frame from its to_json() (georeference.json of a plan, for `reconplan export`).
/// Throws InputError naming `source` (the file it came from) on a missing or malformed field or a
/// value out of range.
std::unique_ptr<GeodeticFrame> frame_from_json(const nlohmann::json& georeference,
                                               const std::string& source = "georeference.json");

}  // namespace reconplan
