#include "reconplan/airspace/airspace.h"

#include <cmath>

namespace reconplan {

// Sphere tracing: clearance(p) is a lower bound on the distance to the unsafe region, so the ball
// of that radius around p is safe and the march may advance by it. Steps that become tiny mean
// the segment grazes the boundary; it is then reported unsafe (conservative) instead of marching
// forever.
bool Airspace::is_segment_safe(const Vec3d& a, const Vec3d& b) const {
  const Vec3d d = b - a;
  const double length = d.norm();
  if (!std::isfinite(length)) return false;
  if (clearance(b) <= 0.0) return false;
  if (length == 0.0) return clearance(a) > 0.0;
  const Vec3d dir = d / length;
  const double min_step = std::max(1e-6, 1e-9 * length);
  constexpr int kMaxSteps = 100000;
  double t = 0.0;
  for (int step = 0; step < kMaxSteps; ++step) {
    const double c = clearance(a + t * dir);
    if (c <= 0.0) return false;
    if (c < min_step) return false;
    t += c;
    if (t >= length) return true;
  }
  return false;
}

}  // namespace reconplan
