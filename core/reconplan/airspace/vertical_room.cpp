#include "reconplan/airspace/vertical_room.h"

#include <cmath>
#include <cstdio>

namespace reconplan {

std::string describe_vertical_room(const Airspace& airspace, const Vec3d& p) {
  const Box3d b = airspace.bounds();
  const double ground = airspace.ground_height(p.head<2>());
  constexpr double kStep = 0.25;
  // Scan the column; keep the safe interval containing p or the one nearest to it.
  double best_lo = NAN, best_hi = NAN, best_gap = INFINITY;
  double lo = NAN;
  for (double z = b.min().z(); z <= b.max().z() + kStep; z += kStep) {
    const bool safe = z <= b.max().z() && airspace.is_safe(Vec3d(p.x(), p.y(), z));
    if (safe && std::isnan(lo)) lo = z;
    if (!safe && !std::isnan(lo)) {
      const double hi = z - kStep;
      const double gap = p.z() < lo ? lo - p.z() : (p.z() > hi ? p.z() - hi : 0.0);
      if (gap < best_gap) best_lo = lo, best_hi = hi, best_gap = gap;
      lo = NAN;
    }
  }
  char text[256];
  if (std::isnan(best_lo)) {
    std::snprintf(text, sizeof text,
                  "no height above (%.1f, %.1f) is safe (ground %.1f m): the obstacles reach into the ceiling there; "
                  "raise airspace.ceiling_above_ground_m or lower airspace.min_distance_m",
                  p.x(), p.y(), ground);
  } else {
    std::snprintf(text, sizeof text,
                  "the safe airspace above (%.1f, %.1f) spans z %.1f-%.1f m (%.1f m thick, ground %.1f m)%s", p.x(), p.y(),
                  best_lo, best_hi, best_hi - best_lo, ground,
                  best_hi - best_lo < 5.0 ? "; that sliver is too thin to route through: raise "
                                            "airspace.ceiling_above_ground_m or lower airspace.min_distance_m"
                                          : "");
  }
  return text;
}

}  // namespace reconplan
