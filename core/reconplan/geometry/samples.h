#pragma once
// Surface samples: the points whose reconstructability the planner optimises (paper §4.3).
#include <cstdint>
#include <vector>

#include "reconplan/geometry/mesh.h"

namespace reconplan {

/// Structure of arrays so backends can upload each field as one contiguous buffer.
struct SampleSet {
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;   ///< unit, pointing out of the surface
  std::vector<float> areas;     ///< m² of surface each sample stands for
  std::vector<std::uint32_t> triangles;  ///< source triangle of each sample

  std::size_t size() const { return positions.size(); }
  bool empty() const { return positions.empty(); }
};

/// Area-uniform stratified sampling at `density_per_m2` (expected count = area · density): each
/// triangle gets floor(area·density) samples plus one with the fractional probability, placed by
/// stratified barycentric sampling. Deterministic for a given seed, independent of thread count.
/// Sample areas add up to the surface area: exactly for triangles with area·density ≥ 1 (each of
/// their n samples gets area/n), in expectation for smaller ones (each sample gets 1/density).
/// Degenerate triangles get no samples; a density that is not positive throws ConfigError.
SampleSet sample_surface(const TriangleMesh& mesh, double density_per_m2, std::uint64_t seed);

}  // namespace reconplan
