#pragma once
// Spatially coherent order and clusters of the surface samples (CPU, no CUDA needed).
//
// The samples are sorted along a Morton (Z-order) curve and cut into clusters of up to
// kClusterSize consecutive samples. A GPU warp processes one (candidate, cluster) pair: its
// lanes trace rays from neighbouring samples to one camera, which keeps them coherent, and whole
// clusters are culled against a candidate's reach (d_max) and frustum with one box test.
#include <cstdint>
#include <vector>

#include "reconplan/geometry/samples.h"

namespace reconplan::cuda {

constexpr std::uint32_t kClusterSize = 32;  ///< = warp size: one lane per sample

struct SampleClusters {
  /// internal index -> index in the SampleSet, and the inverse.
  std::vector<std::uint32_t> external_of_internal;
  std::vector<std::uint32_t> internal_of_external;
  /// Per cluster: box (lo, hi) of its samples, first internal index and count.
  std::vector<float> box_lo, box_hi;   ///< 3 floats per cluster
  std::vector<std::uint32_t> first, count;

  std::size_t num_clusters() const { return first.size(); }
};

SampleClusters build_sample_clusters(const SampleSet& samples);

}  // namespace reconplan::cuda
