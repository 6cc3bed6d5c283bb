#include "reconplan/engine/sample_grid.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "reconplan/util/error.h"

namespace reconplan {

SampleGrid::SampleGrid(std::span<const Vec3f> positions, float cell_size_m, std::size_t max_cells)
    : cell_size_(cell_size_m) {
  if (!(cell_size_m > 0.0f)) throw Error("SampleGrid: cell size must be positive (a caller bug)");
  Box3f box;
  for (const Vec3f& p : positions) box.extend(p);
  if (positions.empty()) box = Box3f(Vec3f::Zero(), Vec3f::Zero());
  const Vec3f extent = box.sizes();
  for (;;) {
    std::size_t total = 1;
    for (int a = 0; a < 3; ++a) {
      dims_[a] = std::max(1, static_cast<int>(std::floor(extent[a] / cell_size_)) + 1);
      total *= static_cast<std::size_t>(dims_[a]);
    }
    if (total <= max_cells) break;
    cell_size_ *= 1.5f;
  }
  origin_ = box.min();
  auto dense_index = [&](const Vec3f& p) {
    std::size_t idx = 0;
    for (int a = 2; a >= 0; --a) {
      const int i = std::clamp(static_cast<int>((p[a] - origin_[a]) / cell_size_), 0, dims_[a] - 1);
      idx = idx * static_cast<std::size_t>(dims_[a]) + static_cast<std::size_t>(i);
    }
    return idx;  // x fastest
  };
  std::vector<std::size_t> cell(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) cell[i] = dense_index(positions[i]);
  sorted_ids_.resize(positions.size());
  std::iota(sorted_ids_.begin(), sorted_ids_.end(), 0u);
  std::stable_sort(sorted_ids_.begin(), sorted_ids_.end(), [&](auto a, auto b) { return cell[a] < cell[b]; });

  dense_.assign(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2], -1);
  cell_of_sorted_.resize(positions.size());
  for (std::uint32_t k = 0; k < sorted_ids_.size(); ++k) {
    const std::size_t d = cell[sorted_ids_[k]];
    if (dense_[d] < 0) {
      dense_[d] = static_cast<std::int32_t>(cell_begin_.size());
      cell_begin_.push_back(k);
      cell_box_.emplace_back();
    }
    cell_of_sorted_[k] = static_cast<std::uint32_t>(dense_[d]);
    cell_box_[dense_[d]].extend(positions[sorted_ids_[k]]);
  }
  cell_begin_.push_back(static_cast<std::uint32_t>(sorted_ids_.size()));
}

void SampleGrid::cells_in_ball(const Vec3f& centre, float radius, std::vector<std::uint32_t>& out) const {
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, static_cast<int>(std::floor((centre[a] - radius - origin_[a]) / cell_size_)));
    hi[a] = std::min(dims_[a] - 1, static_cast<int>(std::floor((centre[a] + radius - origin_[a]) / cell_size_)));
    if (lo[a] > hi[a]) return;
  }
  const float r2 = radius * radius;
  const std::size_t first = out.size();
  for (int z = lo[2]; z <= hi[2]; ++z) {
    for (int y = lo[1]; y <= hi[1]; ++y) {
      const std::size_t row = (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0];
      for (int x = lo[0]; x <= hi[0]; ++x) {
        const std::int32_t c = dense_[row + x];
        if (c < 0) continue;
        if (cell_box_[c].squaredExteriorDistance(centre) <= r2) out.push_back(static_cast<std::uint32_t>(c));
      }
    }
  }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

}  // namespace reconplan
