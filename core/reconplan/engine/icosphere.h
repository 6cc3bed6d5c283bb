#pragma once
// The spherical histogram domain of the orientation search (§4.3): the vertices of a subdivided
// icosahedron (s subdivisions: 10·4^s + 2 vertices; 3 → 642, about 8° apart). One vertex sits at
// the nadir and one at the zenith, so the most common view direction is a bin centre. A
// direction's bin is its nearest vertex, found by a table lookup followed by a greedy walk over
// vertex neighbours (exact: the icosphere is a spherical Delaunay triangulation, on which greedy
// walks reach the nearest vertex).
#include <cstdint>
#include <span>
#include <vector>

#include "reconplan/engine/orientation_rules.h"
#include "reconplan/geometry/types.h"

namespace reconplan {

class Icosphere {
 public:
  explicit Icosphere(int subdivisions = 3);

  std::size_t size() const { return vertices_.size(); }
  const std::vector<Vec3f>& vertices() const { return vertices_; }
  /// Indices of the vertices sharing an edge with vertex v.
  std::span<const std::uint32_t> neighbours(std::uint32_t v) const {
    return {neighbours_.data() + neighbour_offset_[v], neighbours_.data() + neighbour_offset_[v + 1]};
  }
  /// Nearest vertex to the (not necessarily unit, non-zero) direction.
  std::uint32_t nearest(float x, float y, float z) const;
  /// Fast binning for histograms: the nearest vertex of the direction's cell in a cube map
  /// (6 × 64² cells, each much smaller than a bin), so it may differ from nearest() only for
  /// directions within a cell of a bin boundary.
  std::uint32_t bin(float x, float y, float z) const { return icosphere_bin(view(), x, y, z); }
  /// The binning and adjacency tables as flat arrays (what a device copy uploads).
  IcosphereView view() const { return {cube_.data(), neighbour_offset_.data(), neighbours_.data()}; }
  const std::vector<std::uint32_t>& cube_table() const { return cube_; }
  const std::vector<std::uint32_t>& neighbour_offsets() const { return neighbour_offset_; }
  const std::vector<std::uint32_t>& neighbour_list() const { return neighbours_; }
  /// Largest angle (rad) between any direction and its nearest vertex (bin radius).
  double max_bin_radius_rad() const { return bin_radius_; }
  int subdivisions() const { return subdivisions_; }

 private:
  std::uint32_t table_start(float x, float y, float z) const;
  int subdivisions_;
  std::vector<Vec3f> vertices_;
  std::vector<std::uint32_t> neighbour_offset_, neighbours_;  ///< CSR, each vertex's sorted
  // Starting vertex per cell of an (azimuth, z) table; the walk corrects the rest.
  int table_az_ = 0, table_z_ = 0;
  std::vector<std::uint32_t> table_;
  double bin_radius_ = 0.0;
  static constexpr int kCubeCells = kIcosphereCubeCells;
  std::vector<std::uint32_t> cube_;
};

}  // namespace reconplan
