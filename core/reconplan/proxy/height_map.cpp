#include "reconplan/proxy/height_map.h"

#include <algorithm>

namespace reconplan::proxy {

std::size_t HeightMap::count_valid() const {
  return static_cast<std::size_t>(std::count_if(z.begin(), z.end(), [](float v) { return std::isfinite(v); }));
}

std::pair<float, float> HeightMap::height_range() const {
  float lo = std::numeric_limits<float>::infinity(), hi = -std::numeric_limits<float>::infinity();
  for (float v : z) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (lo > hi) return {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::quiet_NaN()};
  return {lo, hi};
}

}  // namespace reconplan::proxy
