#pragma once
// Helpers shared by the scene tests: mesh components and their volumes.
#include <numeric>
#include <vector>

#include "reconplan/geometry/mesh.h"

namespace reconplan::test {

/// Connected components of triangles sharing vertices: component id per triangle.
inline std::vector<int> triangle_components(const TriangleMesh& mesh, int* count) {
  std::vector<int> parent(mesh.num_vertices());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[static_cast<std::size_t>(v)] != v) v = parent[static_cast<std::size_t>(v)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
    return v;
  };
  for (const auto& t : mesh.triangles) {
    parent[static_cast<std::size_t>(find(t[1]))] = find(t[0]);
    parent[static_cast<std::size_t>(find(t[2]))] = find(t[0]);
  }
  std::vector<int> id(mesh.num_vertices(), -1), out;
  *count = 0;
  for (const auto& t : mesh.triangles) {
    int& c = id[static_cast<std::size_t>(find(t[0]))];
    if (c < 0) c = (*count)++;
    out.push_back(c);
  }
  return out;
}

/// Signed volume of each component (positive for outward-oriented closed surfaces).
inline std::vector<double> component_volumes(const TriangleMesh& mesh) {
  int count = 0;
  const std::vector<int> comp = triangle_components(mesh, &count);
  std::vector<double> volume(static_cast<std::size_t>(count), 0.0);
  for (std::size_t i = 0; i < mesh.num_triangles(); ++i) {
    const Vec3d a = mesh.vertices[static_cast<std::size_t>(mesh.triangles[i][0])].cast<double>();
    const Vec3d b = mesh.vertices[static_cast<std::size_t>(mesh.triangles[i][1])].cast<double>();
    const Vec3d c = mesh.vertices[static_cast<std::size_t>(mesh.triangles[i][2])].cast<double>();
    volume[static_cast<std::size_t>(comp[i])] += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

}  // namespace reconplan::test
