#pragma once
// Image operations on height maps (§4.1): the 3×3 median filter against outliers, hole filling,
// the ball dilation that turns a height map into the boundary of the safe airspace, and the
// helpers the airspace needs (coarsening by block maximum, growing by edge clamping, a square
// minimum filter for the ground estimate). Every output cell depends only on the input, so the
// results do not depend on the number of threads.
#include <cstddef>

#include "reconplan/proxy/height_map.h"

namespace reconplan::proxy {

/// Each valid cell becomes the median of the valid cells of its 3×3 neighbourhood (the upper
/// median for an even count, so the value is always one of the inputs). Invalid cells stay invalid.
HeightMap median_filter_3x3(const HeightMap& map);

struct HoleFillStats {
  std::size_t filled = 0;     ///< cells that received a value
  std::size_t passes = 0;     ///< iterations until nothing changed
  std::size_t remaining = 0;  ///< cells still invalid (fewer than three valid neighbours ever)
};
/// The paper's hole filling: repeatedly, every invalid cell with more than two valid cells among
/// its 8 neighbours gets the (upper) median of those neighbours. A pass reads the state left by
/// the previous pass, so the result does not depend on the scan order.
HoleFillStats fill_holes(HeightMap& map);

/// Sets every invalid cell to `value`; returns how many there were.
std::size_t fill_invalid(HeightMap& map, float value);

/// A grid `factor` times coarser whose cells hold the maximum of the (valid) cells they cover;
/// the coarse grid covers the whole input (the last row/column may cover less).
HeightMap block_max(const HeightMap& map, int factor);

/// The grid grown by `cells` on every side; new cells copy the nearest edge cell.
HeightMap extend_clamped(const HeightMap& map, int cells);

/// Maximum filter with a ball of radius r as structuring element, made conservative for the
/// piecewise-constant height field (cell k is the column square_k × (−∞, h_k]):
///   out_j = max over cells k with g_jk < r of  h_k + sqrt(r² − g_jk²),
/// where g_jk is the gap between the squares of cells j and k (0 for j = k and for neighbours).
/// For every point p = (x, y, z) in the square of cell j with z ≥ out_j, the distance from p to
/// every column is at least r (the horizontal distance from p to square k is at least g_jk).
/// All cells must be valid.
HeightMap dilate_ball(const HeightMap& map, double radius);

/// Minimum over the (2·radius_cells + 1)² square window (clamped at the borders), all cells valid.
HeightMap min_filter_square(const HeightMap& map, int radius_cells);

}  // namespace reconplan::proxy
