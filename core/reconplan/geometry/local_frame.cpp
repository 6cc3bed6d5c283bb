#include "reconplan/geometry/local_frame.h"

#include <cmath>
#include <limits>

namespace reconplan {

Vec3d local_origin_for(const Vec3d& lo, const Vec3d& hi) {
  const Vec3d center = 0.5 * (lo + hi);
  return {std::round(center.x()), std::round(center.y()), 0.0};
}

Vec3d automatic_origin_for(std::span<const Vec3d> points) {
  Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3d& p : points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!(lo.x() <= hi.x())) return Vec3d::Zero();  // no finite point
  const double reach = std::max(lo.head<2>().cwiseAbs().maxCoeff(), hi.head<2>().cwiseAbs().maxCoeff());
  return reach > kProjectedCoordinateThreshold_m ? local_origin_for(lo, hi) : Vec3d::Zero();
}

std::vector<Vec3f> to_local_float(std::span<const Vec3d> points, const Vec3d& origin) {
  std::vector<Vec3f> local;
  local.reserve(points.size());
  for (const Vec3d& p : points) local.push_back((p - origin).cast<float>());
  return local;
}

}  // namespace reconplan
