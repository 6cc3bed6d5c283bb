#pragma once
// The static part of the engine on the device: the proxy's BVH and the samples in their Morton
// order with their clusters. Built once in Backend::setup.
#include <cstdint>
#include <vector>

#include "device_buffer.h"
#include "kernel_types.h"
#include "bvh_traversal_types.h"
#include "bvh_layout.h"
#include "sample_clusters.h"

namespace reconplan::cuda {

class DeviceScene {
 public:
  /// Builds the BVH on the CPU and uploads it with the samples. Throws DeviceError.
  DeviceScene(const TriangleMesh& proxy, const SampleSet& samples);

  DeviceBvhView bvh() const { return {nodes_.data(), triangles_.data()}; }
  DeviceSampleView samples() const;
  std::uint32_t num_samples() const { return num_samples_; }
  const SampleClusters& clusters() const { return clusters_; }
  /// Internal (Morton) index → SampleSet index, and the inverse.
  std::uint32_t external(std::uint32_t internal) const { return clusters_.external_of_internal[internal]; }
  std::uint32_t internal(std::uint32_t external) const { return clusters_.internal_of_external[external]; }

  struct BuildFigures {
    double bvh_build_s = 0.0;
    std::size_t bvh_nodes = 0;
    int bvh_depth = 0;
    double bvh_sah_cost = 0.0;
    std::size_t device_bytes = 0;
  };
  const BuildFigures& build_figures() const { return figures_; }

 private:
  DeviceBuffer<BvhNode> nodes_;
  DeviceBuffer<BvhTriangle> triangles_;
  DeviceBuffer<float> position_, normal_, cluster_lo_, cluster_hi_;
  SampleClusters clusters_;
  std::uint32_t num_samples_ = 0;
  BuildFigures figures_;
};

}  // namespace reconplan::cuda
