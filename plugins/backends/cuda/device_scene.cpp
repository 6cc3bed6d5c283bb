#include "device_scene.h"

#include <chrono>
#include <cstring>
#include <limits>
#include <string>

#include "bvh_traversal_constants.h"
#include "reconplan/util/error.h"

namespace reconplan::cuda {
namespace {

std::vector<float> pack4(const std::vector<Vec3f>& values, const std::vector<std::uint32_t>& order) {
  std::vector<float> out(order.size() * 4, 0.0f);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Vec3f& v = values[order[k]];
    out[4 * k] = v.x();
    out[4 * k + 1] = v.y();
    out[4 * k + 2] = v.z();
  }
  return out;
}

float bits_as_float(std::uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

}  // namespace

DeviceScene::DeviceScene(const TriangleMesh& proxy, const SampleSet& samples) {
  if (samples.size() >= std::numeric_limits<std::uint32_t>::max() / 2) {
    throw InputError("cuda backend: " + std::to_string(samples.size()) + " samples exceed the 2^31 the backend indexes");
  }
  const auto start = std::chrono::steady_clock::now();
  const DeviceBvhLayout bvh = layout_device_bvh(proxy);
  figures_.bvh_build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (required_stack_size(bvh) > kTraversalStackSize) {
    throw InputError("cuda backend: the proxy's BVH is " + std::to_string(bvh.depth) +
                     " levels deep, more than the kernels' traversal stack of " +
                     std::to_string(kTraversalStackSize) + "; simplify the proxy mesh");
  }
  figures_.bvh_nodes = bvh.nodes.size();
  figures_.bvh_depth = bvh.depth;
  figures_.bvh_sah_cost = bvh.sah_cost;
  nodes_.upload(bvh.nodes, "the BVH nodes");
  triangles_.upload(bvh.triangles, "the BVH triangles");

  clusters_ = build_sample_clusters(samples);
  num_samples_ = static_cast<std::uint32_t>(samples.size());
  position_.upload(pack4(samples.positions, clusters_.external_of_internal), "sample positions");
  normal_.upload(pack4(samples.normals, clusters_.external_of_internal), "sample normals");
  const std::size_t nc = clusters_.num_clusters();
  std::vector<float> lo(nc * 4), hi(nc * 4);
  for (std::size_t c = 0; c < nc; ++c) {
    for (int a = 0; a < 3; ++a) {
      lo[4 * c + a] = clusters_.box_lo[3 * c + a];
      hi[4 * c + a] = clusters_.box_hi[3 * c + a];
    }
    lo[4 * c + 3] = bits_as_float(clusters_.first[c]);
    hi[4 * c + 3] = bits_as_float(clusters_.count[c]);
  }
  cluster_lo_.upload(lo, "sample clusters");
  cluster_hi_.upload(hi, "sample clusters");
  figures_.device_bytes = nodes_.size() * sizeof(BvhNode) + triangles_.size() * sizeof(BvhTriangle) +
                          (position_.size() + normal_.size() + cluster_lo_.size() + cluster_hi_.size()) * sizeof(float);
}

DeviceSampleView DeviceScene::samples() const {
  DeviceSampleView v;
  v.position = position_.data();
  v.normal = normal_.data();
  v.num_samples = num_samples_;
  v.cluster_lo = cluster_lo_.data();
  v.cluster_hi = cluster_hi_.data();
  v.num_clusters = static_cast<std::uint32_t>(clusters_.num_clusters());
  return v;
}

}  // namespace reconplan::cuda
