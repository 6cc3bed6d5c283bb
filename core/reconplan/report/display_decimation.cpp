#include "reconplan/report/display_decimation.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace reconplan::report {
namespace {

TriangleMesh cluster_vertices(const TriangleMesh& mesh, const Box3f& box, double cell) {
  TriangleMesh out;
  std::unordered_map<std::uint64_t, int> cell_vertex;
  std::vector<int> remap(mesh.vertices.size());
  const bool colored = mesh.vertex_colors.size() == mesh.vertices.size();
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Vec3f rel = mesh.vertices[v] - box.min();
    const auto key = [&](int axis) { return static_cast<std::uint64_t>(std::floor(rel[axis] / cell)) & 0x1fffff; };
    const std::uint64_t id = key(0) | key(1) << 21 | key(2) << 42;
    auto [it, inserted] = cell_vertex.emplace(id, static_cast<int>(out.vertices.size()));
    if (inserted) {
      out.vertices.push_back(mesh.vertices[v]);
      if (colored) out.vertex_colors.push_back(mesh.vertex_colors[v]);
    }
    remap[v] = it->second;
  }
  for (const Vec3i& t : mesh.triangles) {
    const Vec3i r(remap[t[0]], remap[t[1]], remap[t[2]]);
    if (r[0] != r[1] && r[1] != r[2] && r[0] != r[2]) out.triangles.push_back(r);
  }
  return out;
}

}  // namespace

std::vector<std::uint32_t> strided_indices(std::size_t count, std::size_t budget) {
  std::vector<std::uint32_t> indices;
  if (count == 0 || budget == 0) return indices;
  const std::size_t kept = std::min(count, budget);
  indices.reserve(kept);
  for (std::size_t k = 0; k < kept; ++k) indices.push_back(static_cast<std::uint32_t>(k * count / kept));
  return indices;
}

TriangleMesh decimate_for_display(const TriangleMesh& mesh, std::size_t budget) {
  if (mesh.num_triangles() <= budget) return mesh;
  const Box3f box = bounding_box(mesh);
  const Vec3f size = box.sizes();
  // Start from a cell that gives about budget/2 vertices on a surface as large as the box's top.
  double cell = std::sqrt(std::max(1e-6, static_cast<double>(size.x()) * size.y()) / (budget / 2.0));
  TriangleMesh out = cluster_vertices(mesh, box, cell);
  while (out.num_triangles() > budget) {
    cell *= 1.5;
    out = cluster_vertices(mesh, box, cell);
  }
  return out;
}

}  // namespace reconplan::report
