#pragma once
// A uniform grid over the samples for the range queries of the engine ("which samples lie within
// d_max of this camera?"). Samples are sorted by cell, so a backend that stores them in this order
// gets each cell as one contiguous range of ids (and coherent rays when it walks a cell).
#include <cstdint>
#include <span>
#include <vector>

#include "reconplan/geometry/types.h"

namespace reconplan {

class SampleGrid {
 public:
  /// The cell size is enlarged if the grid would have more than `max_cells` cells.
  SampleGrid(std::span<const Vec3f> positions, float cell_size_m, std::size_t max_cells = 1u << 22);

  /// sorted_ids()[k]: the original id of the k-th sample in cell order.
  const std::vector<std::uint32_t>& sorted_ids() const { return sorted_ids_; }
  std::uint32_t num_cells() const { return static_cast<std::uint32_t>(cell_begin_.size() - 1); }
  /// Samples of cell c occupy positions [cell_begin(c), cell_end(c)) of the sorted order.
  std::uint32_t cell_begin(std::uint32_t c) const { return cell_begin_[c]; }
  std::uint32_t cell_end(std::uint32_t c) const { return cell_begin_[c + 1]; }
  /// Tight bounding box of the samples of cell c.
  const Box3f& cell_box(std::uint32_t c) const { return cell_box_[c]; }
  /// Cell of the k-th sample in sorted order.
  std::uint32_t cell_of_sorted(std::uint32_t k) const { return cell_of_sorted_[k]; }
  float cell_size() const { return cell_size_; }

  /// Non-empty cells whose box intersects the ball, in ascending order, appended to `out`.
  void cells_in_ball(const Vec3f& centre, float radius, std::vector<std::uint32_t>& out) const;

 private:
  float cell_size_;
  Vec3f origin_ = Vec3f::Zero();
  int dims_[3] = {1, 1, 1};
  std::vector<std::int32_t> dense_;          ///< dense cell index → compact non-empty cell or -1
  std::vector<std::uint32_t> sorted_ids_;
  std::vector<std::uint32_t> cell_begin_;    ///< compact cells, plus one end marker
  std::vector<Box3f> cell_box_;
  std::vector<std::uint32_t> cell_of_sorted_;
};

}  // namespace reconplan
