#pragma once
// Uniform refinement of a mesh to a maximum edge length, keeping it watertight: an edge is always
// split at its midpoint in both of its triangles (conforming longest-edge bisection). Used to
// make dense variants of the scenes (GPU benchmarks need ~1M triangles); the lean meshes that
// planning uses come straight from the generator.
#include <cstdint>
#include <type_traits>
#include <vector>

#include "reconplan/geometry/mesh.h"

namespace reconplan::scene {

/// Splits triangles until no edge is longer than max_edge_m. `labels` (one value per triangle,
/// or empty) are carried over to the pieces. max_edge_m must be > 0.
template <typename... Labels>
void refine_to_edge_length(TriangleMesh& mesh, double max_edge_m, std::vector<Labels>&... labels);

/// Non-template core: returns, for every new triangle, the index of the triangle it came from.
std::vector<std::uint32_t> refine_mesh_to_edge_length(TriangleMesh& mesh, double max_edge_m);

template <typename... Labels>
void refine_to_edge_length(TriangleMesh& mesh, double max_edge_m, std::vector<Labels>&... labels) {
  const std::vector<std::uint32_t> origin = refine_mesh_to_edge_length(mesh, max_edge_m);
  auto remap = [&](auto& values) {
    if (values.empty()) return;
    std::remove_reference_t<decltype(values)> out(origin.size());
    for (std::size_t i = 0; i < origin.size(); ++i) out[i] = values[origin[i]];
    values = std::move(out);
  };
  (remap(labels), ...);
}

}  // namespace reconplan::scene
