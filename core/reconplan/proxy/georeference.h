#pragma once
// Where the local frame of a proxy lies on Earth. The planner works in local metres (x east,
// y north, z up) around `origin`; inputs in a projected reference system (a DSM in UTM, a CityJSON
// model in RD New) are shifted by `origin` so that single-precision meshes keep millimetres.
// Mission writers convert back with to_crs() and then to WGS 84 latitude/longitude/height with PROJ
// (reconplan/mission/geodetic.h), using definition(). Note the local axes are the CRS's grid axes
// (easting, northing), which differ from true north by the grid convergence (several degrees at
// the edge of a UTM zone); the mission writers correct headings for it.
#include <string>

#include <nlohmann/json.hpp>

#include "reconplan/geometry/local_frame.h"  // local_origin_for
#include "reconplan/geometry/types.h"

namespace reconplan::proxy {

struct Georeference {
  int epsg = 0;               ///< EPSG code of the horizontal (or compound) CRS; 0 if unknown
  std::string wkt;            ///< WKT of the CRS where the input had one (DSM rasters); else empty
  std::string crs_name;       ///< the reference system as the input wrote it (a CityJSON URL, proxy.crs)
  Vec3d origin = Vec3d::Zero();  ///< CRS coordinates of the local origin (local = crs − origin)

  bool known() const { return epsg != 0 || !wkt.empty() || !crs_name.empty(); }
  /// The CRS as PROJ reads it: the WKT, else EPSG:<code>, else the name as written.
  std::string definition() const;
  Vec3d to_crs(const Vec3d& local) const { return local + origin; }
  Vec3d to_local(const Vec3d& crs) const { return crs - origin; }
  nlohmann::json to_json() const;
};

/// The EPSG code in a CRS name: "EPSG:28992", "urn:ogc:def:crs:EPSG::7415",
/// "https://www.opengis.net/def/crs/EPSG/0/7415" (and the http:// variant); 0 if none.
int parse_epsg_code(const std::string& crs_name);

}  // namespace reconplan::proxy
