#pragma once
// Test fixture shared by the tour, trajectory and mission tests: a box of flyable air with a wall
// slab standing on the ground (a box minus a box), with an exact clearance (signed distance), so
// that is_segment_safe's sphere tracing is exact.
#include <algorithm>
#include <string>

#include "reconplan/airspace/airspace.h"

namespace reconplan::testing {

class WallAirspace final : public Airspace {
 public:
  /// Air: `air` (ground at air.min().z()); obstacle: `wall` (may be empty: no wall).
  WallAirspace(Box3d air, Box3d wall) : air_(air), wall_(wall) {}

  /// 110 × 110 m of air from z = 0 to 60 m with a wall across the middle (x in [50, 60]) from
  /// y = 0 to y = 100 and up to 45 m: paths can go around its north end or over it.
  static WallAirspace standard() {
    return WallAirspace(Box3d(Vec3d(0, 0, 0), Vec3d(110, 110, 60)), Box3d(Vec3d(50, -10, -10), Vec3d(60, 100, 45)));
  }

  bool is_safe(const Vec3d& p) const override { return clearance(p) > 0.0; }

  double clearance(const Vec3d& p) const override {
    // Inside the air box: distance to its faces; outside the wall: distance to the wall.
    const Vec3d to_min = p - air_.min(), to_max = air_.max() - p;
    const double inside_air = std::min(to_min.minCoeff(), to_max.minCoeff());
    if (wall_.isEmpty()) return inside_air;
    const Vec3d outside = (wall_.min() - p).cwiseMax(p - wall_.max());
    const double to_wall = outside.maxCoeff() > 0.0 ? outside.cwiseMax(0.0).norm() : outside.maxCoeff();
    return std::min(inside_air, to_wall);
  }

  Box3d bounds() const override { return air_; }
  double ground_height(const Vec2d& xy) const override {
    if (!wall_.isEmpty() && xy.x() >= wall_.min().x() && xy.x() <= wall_.max().x() && xy.y() >= wall_.min().y() &&
        xy.y() <= wall_.max().y()) {
      return wall_.max().z();
    }
    return air_.min().z();
  }
  std::string description() const override { return "test box with a wall"; }

 private:
  Box3d air_;
  Box3d wall_;
};

}  // namespace reconplan::testing
