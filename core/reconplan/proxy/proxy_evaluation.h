#pragma once
// How far a proxy is from the ground truth of a built-in scene where it matters most for the
// planner: on the roofs (what a nadir capture sees). Distances are measured between dense surface
// samples and the other mesh (closest points), in both directions:
//   truth → proxy: samples of the true roofs, distance to the proxy surface;
//   proxy → truth: samples of the proxy's upward faces whose nearest true surface is a roof,
//                  distance to the true roofs.
// The Hausdorff distance is the larger of the two maxima (up to the sampling density).
#include <cstdint>

#include <nlohmann/json.hpp>

#include "reconplan/geometry/mesh.h"
#include "reconplan/scene/urban_scene.h"

namespace reconplan::proxy {

struct RoofDistance {
  double truth_to_proxy_max = 0, truth_to_proxy_mean = 0;
  double proxy_to_truth_max = 0, proxy_to_truth_mean = 0;
  double hausdorff = 0;
  std::size_t truth_samples = 0, proxy_samples = 0;
  nlohmann::json to_json() const;
};

/// Throws InputError if the scene has no roofs (e.g. a user mesh without surface kinds).
RoofDistance roof_distance(const TriangleMesh& proxy, const UrbanScene& truth, double density_per_m2 = 4.0,
                           std::uint64_t seed = 1);

}  // namespace reconplan::proxy
