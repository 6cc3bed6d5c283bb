#include "reconplan/mission/geodetic.h"

#include <cmath>
#include <string>

#include <GeographicLib/LocalCartesian.hpp>

#include "reconplan/util/error.h"

namespace reconplan {

void GeodeticOrigin::check() const {
  if (!std::isfinite(latitude_deg) || latitude_deg < -90.0 || latitude_deg > 90.0) {
    throw ConfigError("mission.geodetic_origin.lat must be in [-90, 90] degrees, got " + std::to_string(latitude_deg));
  }
  if (!std::isfinite(longitude_deg) || longitude_deg < -180.0 || longitude_deg > 180.0) {
    throw ConfigError("mission.geodetic_origin.lon must be in [-180, 180] degrees, got " + std::to_string(longitude_deg));
  }
  if (!std::isfinite(height_m)) throw ConfigError("mission.geodetic_origin.h must be finite");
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

}  // namespace reconplan
