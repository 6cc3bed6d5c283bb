#include "reconplan/proxy/height_map_filters.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace reconplan::proxy {
namespace {

/// Upper median of the first n values (reorders them).
float upper_median(float* values, int n) {
  std::nth_element(values, values + n / 2, values + n);
  return values[n / 2];
}

template <typename RowFunction>
void for_each_row(int rows, RowFunction&& row_function) {
  tbb::parallel_for(tbb::blocked_range<int>(0, rows), [&](const tbb::blocked_range<int>& range) {
    for (int j = range.begin(); j != range.end(); ++j) row_function(j);
  });
}

/// 1D sliding-window minimum (window [k − r, k + r] clamped), O(n) with a monotone deque.
void sliding_min(const float* in, float* out, int n, std::ptrdiff_t stride, int r) {
  std::deque<int> window;  // indices with increasing values
  int next = 0;
  for (int k = 0; k < n; ++k) {
    const int hi = std::min(n - 1, k + r);
    for (; next <= hi; ++next) {
      while (!window.empty() && in[window.back() * stride] >= in[next * stride]) window.pop_back();
      window.push_back(next);
    }
    while (window.front() < k - r) window.pop_front();
    out[k * stride] = in[window.front() * stride];
  }
}

}  // namespace

HeightMap median_filter_3x3(const HeightMap& map) {
  HeightMap out = map;
  for_each_row(map.height, [&](int j) {
    std::array<float, 9> window{};
    for (int i = 0; i < map.width; ++i) {
      if (!map.valid(i, j)) continue;
      int n = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          if (map.inside(i + di, j + dj) && map.valid(i + di, j + dj)) window[n++] = map.at(i + di, j + dj);
      out.at(i, j) = upper_median(window.data(), n);
    }
  });
  return out;
}

HoleFillStats fill_holes(HeightMap& map) {
  HoleFillStats stats;
  // Candidates: invalid cells next to a valid one. Only cells next to a newly filled cell can
  // become fillable later, so each pass only looks at those.
  std::vector<std::size_t> candidates;
  std::vector<char> queued(map.num_cells(), 0);
  auto queue_invalid_neighbours = [&](int i, int j) {
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int a = i + di, b = j + dj;
        if (!map.inside(a, b) || map.valid(a, b)) continue;
        const std::size_t k = map.index(a, b);
        if (!queued[k]) {
          queued[k] = 1;
          candidates.push_back(k);
        }
      }
  };
  for (int j = 0; j < map.height; ++j)
    for (int i = 0; i < map.width; ++i)
      if (map.valid(i, j)) queue_invalid_neighbours(i, j);

  std::vector<std::pair<std::size_t, float>> assignments;
  while (!candidates.empty()) {
    std::sort(candidates.begin(), candidates.end());
    assignments.clear();
    std::vector<std::size_t> waiting;
    for (std::size_t k : candidates) {
      const int i = static_cast<int>(k % map.width), j = static_cast<int>(k / map.width);
      std::array<float, 8> values{};
      int n = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          if ((di || dj) && map.inside(i + di, j + dj) && map.valid(i + di, j + dj))
            values[n++] = map.at(i + di, j + dj);
      if (n > 2) assignments.emplace_back(k, upper_median(values.data(), n));
      else waiting.push_back(k);
    }
    if (assignments.empty()) break;
    ++stats.passes;
    for (auto [k, v] : assignments) map.z[k] = v;  // synchronous update: a pass sees the old state
    stats.filled += assignments.size();
    candidates = std::move(waiting);
    for (auto [k, v] : assignments) {
      queued[k] = 0;
      queue_invalid_neighbours(static_cast<int>(k % map.width), static_cast<int>(k / map.width));
    }
  }
  stats.remaining = map.num_cells() - map.count_valid();
  return stats;
}

std::size_t fill_invalid(HeightMap& map, float value) {
  std::size_t n = 0;
  for (float& v : map.z)
    if (!std::isfinite(v)) {
      v = value;
      ++n;
    }
  return n;
}

HeightMap block_max(const HeightMap& map, int factor) {
  if (factor < 1) throw std::invalid_argument("block_max: factor must be >= 1");
  const int w = (map.width + factor - 1) / factor, h = (map.height + factor - 1) / factor;
  HeightMap out(w, h, map.cell_size * factor, map.origin);
  for_each_row(h, [&](int J) {
    for (int I = 0; I < w; ++I) {
      float best = -std::numeric_limits<float>::infinity();
      for (int j = J * factor; j < std::min(map.height, (J + 1) * factor); ++j)
        for (int i = I * factor; i < std::min(map.width, (I + 1) * factor); ++i)
          if (map.valid(i, j)) best = std::max(best, map.at(i, j));
      out.at(I, J) = std::isfinite(best) ? best : std::numeric_limits<float>::quiet_NaN();
    }
  });
  return out;
}

HeightMap extend_clamped(const HeightMap& map, int cells) {
  HeightMap out(map.width + 2 * cells, map.height + 2 * cells, map.cell_size,
                map.origin - Vec2d::Constant(cells * map.cell_size));
  for (int j = 0; j < out.height; ++j)
    for (int i = 0; i < out.width; ++i)
      out.at(i, j) = map.at(std::clamp(i - cells, 0, map.width - 1), std::clamp(j - cells, 0, map.height - 1));
  return out;
}

HeightMap dilate_ball(const HeightMap& map, double radius) {
  struct Offset {
    int di, dj;
    float add;
  };
  const double c = map.cell_size;
  const int reach = static_cast<int>(std::ceil(radius / c)) + 1;
  std::vector<Offset> offsets;
  for (int dj = -reach; dj <= reach; ++dj)
    for (int di = -reach; di <= reach; ++di) {
      const double gx = std::max(0, std::abs(di) - 1) * c, gy = std::max(0, std::abs(dj) - 1) * c;
      const double g2 = gx * gx + gy * gy;
      if (g2 < radius * radius || (di == 0 && dj == 0))
        // Rounded up to the next float so that the stored bound never undercuts the exact one.
        offsets.push_back({di, dj, std::nextafter(static_cast<float>(std::sqrt(radius * radius - g2)),
                                                  std::numeric_limits<float>::infinity())});
    }
  HeightMap out(map.width, map.height, c, map.origin, -std::numeric_limits<float>::infinity());
  for_each_row(map.height, [&](int j) {
    float* row = &out.z[out.index(0, j)];
    for (const Offset& o : offsets) {
      const int src_row = j + o.dj;
      if (src_row < 0 || src_row >= map.height) continue;
      const float* src = &map.z[map.index(0, src_row)];
      const int i0 = std::max(0, -o.di), i1 = std::min(map.width, map.width - o.di);
      for (int i = i0; i < i1; ++i) row[i] = std::max(row[i], src[i + o.di] + o.add);
    }
    // The float sum rounds to nearest; one ulp up restores the upper bound.
    for (int i = 0; i < map.width; ++i) row[i] = std::nextafter(row[i], std::numeric_limits<float>::infinity());
  });
  return out;
}

HeightMap min_filter_square(const HeightMap& map, int radius_cells) {
  HeightMap tmp = map, out = map;
  for_each_row(map.height, [&](int j) {
    sliding_min(&map.z[map.index(0, j)], &tmp.z[tmp.index(0, j)], map.width, 1, radius_cells);
  });
  tbb::parallel_for(0, map.width, [&](int i) {
    sliding_min(&tmp.z[tmp.index(i, 0)], &out.z[out.index(i, 0)], map.height, map.width, radius_cells);
  });
  return out;
}

}  // namespace reconplan::proxy
