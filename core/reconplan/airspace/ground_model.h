#pragma once
// The ground below the drone (issue 16): heights on a regular grid of nodes, bilinear in between.
// The airspace measures its floor and ceiling from it (the "120 m above ground" rule of most
// aviation authorities refers to the ground below the aircraft, not to the lowest point of the
// scene), and the initial network flies its altitude above it.
//
// Where the data has no explicit terrain (a DSM, a point cloud, a mesh) the ground is estimated as
// the morphological opening of the top surface: an erosion (minimum filter) followed by a dilation
// (maximum filter) with the same square window. The opening removes everything narrower than the
// window (buildings, trees, vehicles) and keeps the terrain: a planar slope and a step wider than
// the window come through unchanged, unlike the minimum alone, which drops a slope by
// slope × window. It is never above the surface it was made from.
#include <string>
#include <utility>
#include <vector>

#include "reconplan/geometry/types.h"

namespace reconplan {

struct GroundGrid {
  Vec2d origin = Vec2d::Zero();  ///< (x, y) of node (0, 0)
  double spacing = 1.0;          ///< metres between nodes
  int nx = 0, ny = 0;            ///< nodes along x and y
  std::vector<float> heights;    ///< nx · ny, row-major in y; finite
  std::string source;            ///< how it was made, for logs and summary.json

  bool empty() const { return nx < 1 || ny < 1 || heights.empty(); }
  float at(int i, int j) const { return heights[static_cast<std::size_t>(j) * nx + i]; }
  float& at(int i, int j) { return heights[static_cast<std::size_t>(j) * nx + i]; }
  /// Bilinear between nodes; outside the grid the nearest border value (clamped).
  double height_at(const Vec2d& xy) const;
  /// Lowest and highest node.
  std::pair<float, float> range() const;
};

/// The grid as a function of (x, y) is Lipschitz with the steepest node-to-node slope: inside a
/// cell each partial derivative of the bilinear interpolant is a convex combination of the slopes
/// of the cell's two edges along that axis. `slopes` gives that steepest slope per cell over the
/// cell and its eight neighbours (so it bounds the slope over any disc of radius ≤ spacing around
/// a point of the cell), and the steepest slope overall.
struct GroundSlopes {
  std::vector<float> neighbourhood;  ///< (nx − 1)·(ny − 1) cells, max of |∇| over the 3×3 block
  double global = 0.0;
};
GroundSlopes ground_slopes(const GroundGrid& ground);

/// Minimum (erode) or maximum (dilate) over the (2·radius + 1)² square window of nodes, clamped at
/// the borders; O(nodes) whatever the radius (monotone-queue sliding window, separable).
std::vector<float> square_filter(const std::vector<float>& values, int nx, int ny, int radius, bool minimum);

/// The morphological opening of a top-surface grid with a square window of half-width `radius_m`
/// (see above). `surface.heights` must be finite.
GroundGrid ground_by_opening(const GroundGrid& surface, double radius_m);

}  // namespace reconplan
