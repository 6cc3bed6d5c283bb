#pragma once
// Surface samples: the points whose reconstructability the planner optimises (paper §4.3).
#include <cstdint>
#include <functional>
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

/// Which part of a mesh is sampled: the target triangles (proxy.targets) inside the area of
/// interest. Triangles outside the selection get no samples and cost no memory.
struct SampleSelection {
  const std::vector<std::uint8_t>* triangles = nullptr;  ///< 1: sample the triangle; null: all
  Eigen::AlignedBox2d area_bounds;                                     ///< empty: everywhere
  /// Exact test of the area of interest for each sample (x, y); empty: the whole of area_bounds.
  std::function<bool(const Vec2d&)> inside_area;

  bool restricts() const { return triangles != nullptr || !area_bounds.isEmpty() || static_cast<bool>(inside_area); }
};

/// Area-uniform stratified sampling at `density_per_m2` (expected count = area · density): each
/// triangle gets floor(area·density) samples plus one with the fractional probability, placed by
/// stratified barycentric sampling. Deterministic for a given seed, independent of thread count.
/// Sample areas add up to the surface area: exactly for triangles with area·density ≥ 1 (each of
/// their n samples gets area/n), in expectation for smaller ones (each sample gets 1/density).
/// Degenerate triangles get no samples; a density that is not positive throws ConfigError.
/// With a selection, samples outside it are left out (the others stay exactly as without it).
/// More than 400 million samples (about 13 GB for the sample arrays alone) throw ConfigError
/// naming sampling.density_per_m2, the area and what to do, before anything is allocated.
SampleSet sample_surface(const TriangleMesh& mesh, double density_per_m2, std::uint64_t seed,
                         const SampleSelection& selection = {});

/// Keeps the samples i with keep(i), in order; returns how many were removed.
std::size_t retain_samples(SampleSet& samples, const std::function<bool(std::size_t)>& keep);

}  // namespace reconplan
