#pragma once
// Where the initial network's views may be: not merely safe, but this far inside. A point
// exactly on the boundary (clearance ~0: a grid view min_distance_m from a wall, a 0.5 m search
// step landing on a roof at a multiple of 0.5 m plus min_distance_m) is safe, yet no segment out
// of it can be shown safe by sphere tracing, so the trajectory stage could not fly to it (seen on
// a 1 km² district: "no collision-free route" between two such views 2.6 m apart). Such views
// are moved like unsafe ones.
#include "reconplan/airspace/airspace.h"

namespace reconplan {

inline constexpr double kPlacementClearanceM = 0.1;

/// True if p is safe with at least kPlacementClearanceM of clearance.
inline bool safe_for_placement(const Airspace& airspace, const Vec3d& p) {
  return airspace.clearance(p) >= kPlacementClearanceM && airspace.is_safe(p);
}

}  // namespace reconplan
