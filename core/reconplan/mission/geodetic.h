#pragma once
// Local ENU ↔ geodetic (WGS84 latitude, longitude, ellipsoidal height) about a geodetic origin,
// the point that ENU (0, 0, 0) stands for (GeographicLib LocalCartesian).
#include <memory>

#include "reconplan/geometry/types.h"

namespace reconplan {

struct GeodeticOrigin {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  ///< ellipsoidal height of ENU z = 0

  /// Throws ConfigError naming the bad field (latitude outside [-90, 90], longitude outside
  /// [-180, 180], non-finite values).
  void check() const;
};

struct Geodetic {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;
};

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

}  // namespace reconplan
