#pragma once
// A regular grid of heights over the (x, y) plane, z up: the 2.5D scene representation of §4.1.
// Cell (i, j) covers [x0 + i·c, x0 + (i+1)·c) × [y0 + j·c, y0 + (j+1)·c); invalid cells hold NaN.
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "reconplan/geometry/types.h"

namespace reconplan::proxy {

struct HeightMap {
  int width = 0;              ///< cells along x
  int height = 0;             ///< cells along y
  double cell_size = 1.0;     ///< metres
  Vec2d origin = Vec2d::Zero();  ///< (x, y) of the lower-left corner of cell (0, 0)
  std::vector<float> z;       ///< row-major in y: z[j·width + i]; NaN = no data

  HeightMap() = default;
  HeightMap(int w, int h, double cell, const Vec2d& lower_left,
            float fill = std::numeric_limits<float>::quiet_NaN())
      : width(w), height(h), cell_size(cell), origin(lower_left),
        z(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill) {}

  std::size_t num_cells() const { return z.size(); }
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(width) + static_cast<std::size_t>(i);
  }
  float& at(int i, int j) { return z[index(i, j)]; }
  float at(int i, int j) const { return z[index(i, j)]; }
  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < width && j < height; }
  bool valid(int i, int j) const { return std::isfinite(at(i, j)); }

  Vec2d cell_center(int i, int j) const {
    return origin + Vec2d((i + 0.5) * cell_size, (j + 0.5) * cell_size);
  }
  /// Column and row of the cell containing x or y (may be outside the grid).
  int column_of(double x) const { return static_cast<int>(std::floor((x - origin.x()) / cell_size)); }
  int row_of(double y) const { return static_cast<int>(std::floor((y - origin.y()) / cell_size)); }
  double max_x() const { return origin.x() + width * cell_size; }
  double max_y() const { return origin.y() + height * cell_size; }

  std::size_t count_valid() const;
  /// Lowest and highest valid height (NaN, NaN if no cell is valid).
  std::pair<float, float> height_range() const;
};

}  // namespace reconplan::proxy
