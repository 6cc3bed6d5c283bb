#pragma once
// Collision-free legs without OMPL, for the trajectory stage: a leg whose straight line leaves the
// airspace (reported by the two_opt tour, or a transit to or from home between flights) is routed
// by A* on a lazily evaluated grid over the airspace bounds (26-connected), then shortened by
// removing every vertex that a safe straight segment can skip. The result is a polyline whose
// every segment passed Airspace::is_segment_safe.
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "reconplan/airspace/airspace.h"

namespace reconplan {

class LegRouter {
 public:
  /// `resolution_m`: grid spacing; `max_expansions`: A* gives up after this many nodes.
  LegRouter(const Airspace& airspace, double resolution_m = 2.0, std::size_t max_expansions = 2'000'000);

  /// A safe polyline from a to b (both end points included; two points when the straight leg is
  /// safe), or nothing if a or b is unsafe or no path exists at this resolution.
  std::optional<std::vector<Vec3d>> route(const Vec3d& a, const Vec3d& b) const;

  /// Removes vertices that safe straight segments can skip (end points kept).
  std::vector<Vec3d> shortcut(const std::vector<Vec3d>& polyline) const;

 private:
  using Cell = std::int64_t;
  Cell cell_index(int i, int j, int k) const;
  Vec3d cell_center(Cell c) const;
  double cell_clearance(Cell c) const;  ///< cached; <= 0 for unsafe cells
  bool edge_safe(Cell from, Cell to) const;
  std::vector<Cell> attach(const Vec3d& p) const;  ///< safe cells p connects to by a safe segment

  const Airspace& airspace_;
  double resolution_;
  std::size_t max_expansions_;
  Vec3d origin_;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  mutable std::unordered_map<Cell, double> clearance_cache_;
};

}  // namespace reconplan
