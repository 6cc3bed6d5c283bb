#pragma once
// Thinning for display only: the page draws at most a budget of samples, triangles and path
// points so that city-size plans open fast; the plan's files keep everything.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "reconplan/geometry/mesh.h"

namespace reconplan::report {

/// Indices 0..count-1 thinned to at most `budget` by an even stride (deterministic; the samples
/// of a plan are stratified per triangle, so a stride keeps them spread over the surface).
std::vector<std::uint32_t> strided_indices(std::size_t count, std::size_t budget);

/// The mesh itself if it has at most `budget` triangles, else a vertex-clustering simplification
/// (vertices merged on a grid whose cell doubles until the budget is met; degenerate triangles
/// dropped). Vertex colours are kept (those of a cell's first vertex).
TriangleMesh decimate_for_display(const TriangleMesh& mesh, std::size_t budget);

}  // namespace reconplan::report
