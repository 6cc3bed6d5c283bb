#include "reconplan/proxy/proxy_evaluation.h"

#include <algorithm>
#include <atomic>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "reconplan/geometry/samples.h"
#include "reconplan/geometry/triangle_bvh.h"
#include "reconplan/util/error.h"

namespace reconplan::proxy {
namespace {

struct Accumulated {
  double max = 0, sum = 0;
  std::size_t count = 0;
};

/// Distances from the samples accepted by `keep` to `target`, in parallel (order-independent sums).
template <typename Keep>
Accumulated distances(const SampleSet& samples, const TriangleBvh& target, Keep&& keep) {
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, samples.size(), 1024), Accumulated{},
      [&](const tbb::blocked_range<std::size_t>& range, Accumulated acc) {
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          if (!keep(k)) continue;
          const double d = target.closest_point(samples.positions[k].cast<double>()).distance;
          acc.max = std::max(acc.max, d);
          acc.sum += d;
          ++acc.count;
        }
        return acc;
      },
      [](Accumulated a, const Accumulated& b) {
        a.max = std::max(a.max, b.max);
        a.sum += b.sum;
        a.count += b.count;
        return a;
      });
}

}  // namespace

nlohmann::json RoofDistance::to_json() const {
  return {{"hausdorff_m", hausdorff},
          {"truth_to_proxy_max_m", truth_to_proxy_max},
          {"truth_to_proxy_mean_m", truth_to_proxy_mean},
          {"proxy_to_truth_max_m", proxy_to_truth_max},
          {"proxy_to_truth_mean_m", proxy_to_truth_mean},
          {"truth_samples", truth_samples},
          {"proxy_samples", proxy_samples}};
}

RoofDistance roof_distance(const TriangleMesh& proxy, const UrbanScene& truth, double density_per_m2, std::uint64_t seed) {
  if (truth.triangle_kinds.size() != truth.mesh.num_triangles())
    throw InputError("roof distance: the scene has no surface kinds (a user mesh?), so its roofs are unknown");
  std::vector<SurfaceKind> not_roof = {SurfaceKind::Ground, SurfaceKind::GroundBase, SurfaceKind::Wall,
                                       SurfaceKind::Overhang};
  const TriangleMesh roofs = mesh_without(truth, not_roof);
  if (roofs.empty()) throw InputError("roof distance: the scene has no roofs");
  const TriangleBvh proxy_bvh(proxy), roof_bvh(roofs), truth_bvh(truth.mesh);

  RoofDistance r;
  const SampleSet roof_samples = sample_surface(roofs, density_per_m2, seed);
  const Accumulated t2p = distances(roof_samples, proxy_bvh, [](std::size_t) { return true; });
  // Proxy samples on upward faces whose nearest true surface is a roof: the proxy's roofs.
  const SampleSet proxy_samples = sample_surface(proxy, density_per_m2, seed + 1);
  const Accumulated p2t = distances(proxy_samples, roof_bvh, [&](std::size_t k) {
    if (proxy_samples.normals[k].z() < 0.5f) return false;
    const auto nearest = truth_bvh.closest_point(proxy_samples.positions[k].cast<double>());
    return std::isfinite(nearest.distance) && truth.triangle_kinds[nearest.triangle] == SurfaceKind::Roof;
  });
  r.truth_samples = t2p.count;
  r.proxy_samples = p2t.count;
  r.truth_to_proxy_max = t2p.max;
  r.truth_to_proxy_mean = t2p.count ? t2p.sum / t2p.count : 0.0;
  r.proxy_to_truth_max = p2t.max;
  r.proxy_to_truth_mean = p2t.count ? p2t.sum / p2t.count : 0.0;
  r.hausdorff = std::max(r.truth_to_proxy_max, r.proxy_to_truth_max);
  return r;
}

}  // namespace reconplan::proxy
