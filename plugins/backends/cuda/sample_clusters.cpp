#include "sample_clusters.h"

#include <algorithm>
#include <numeric>

namespace reconplan::cuda {
namespace {

// Spreads the low 10 bits of v so that two zero bits separate each.
std::uint32_t spread_bits(std::uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

}  // namespace

SampleClusters build_sample_clusters(const SampleSet& samples) {
  SampleClusters out;
  const std::size_t n = samples.size();
  if (n == 0) return out;
  Box3f box;
  for (const Vec3f& p : samples.positions) box.extend(p);
  const Vec3f extent = (box.max() - box.min()).cwiseMax(Vec3f::Constant(1e-6f));
  const float cell = extent.maxCoeff() / 1023.0f;  // a cubic grid keeps clusters compact on walls too
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3f q = (samples.positions[i] - box.min()) / cell;
    const auto c = [&](int a) { return static_cast<std::uint32_t>(std::clamp(q[a], 0.0f, 1023.0f)); };
    const std::uint64_t morton = spread_bits(c(0)) | (spread_bits(c(1)) << 1) | (spread_bits(c(2)) << 2);
    key[i] = (morton << 32) | i;  // the index breaks ties: the order is deterministic
  }
  std::sort(key.begin(), key.end());
  out.external_of_internal.resize(n);
  out.internal_of_external.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto e = static_cast<std::uint32_t>(key[k] & 0xffffffffu);
    out.external_of_internal[k] = e;
    out.internal_of_external[e] = static_cast<std::uint32_t>(k);
  }
  for (std::size_t first = 0; first < n; first += kClusterSize) {
    const std::size_t end = std::min(n, first + kClusterSize);
    Box3f b;
    for (std::size_t k = first; k < end; ++k) b.extend(samples.positions[out.external_of_internal[k]]);
    for (int a = 0; a < 3; ++a) {
      out.box_lo.push_back(b.min()[a]);
      out.box_hi.push_back(b.max()[a]);
    }
    out.first.push_back(static_cast<std::uint32_t>(first));
    out.count.push_back(static_cast<std::uint32_t>(end - first));
  }
  return out;
}

}  // namespace reconplan::cuda
