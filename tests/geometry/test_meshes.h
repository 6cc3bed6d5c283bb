#pragma once
// Small meshes built in code for the geometry and IO tests.
#include <random>

#include "reconplan/geometry/mesh.h"

namespace reconplan::test {

/// Axis-aligned box [lo, hi], 12 triangles, counter-clockwise seen from outside.
inline TriangleMesh make_box(const Vec3f& lo, const Vec3f& hi) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {  // corner i has x = bit 0, y = bit 1, z = bit 2
    mesh.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  }
  // Each face as a quad in counter-clockwise order seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.emplace_back(q[0], q[1], q[2]);
    mesh.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return mesh;
}

inline TriangleMesh make_unit_cube() { return make_box(Vec3f::Zero(), Vec3f::Ones()); }

/// Horizontal square [0, size]² at height z, cut into cells × cells quads (2 triangles each),
/// normals up.
inline TriangleMesh make_plane(float size, int cells, float z = 0.0f) {
  TriangleMesh mesh;
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      mesh.vertices.emplace_back(size * i / cells, size * j / cells, z);
    }
  }
  const auto at = [&](int i, int j) { return j * (cells + 1) + i; };
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      mesh.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      mesh.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return mesh;
}

/// n independent random triangles with vertices in [0, extent]³ and edges up to `size`.
inline TriangleMesh make_triangle_soup(int n, float extent, float size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> where(0.0f, extent), offset(-size, size);
  TriangleMesh mesh;
  for (int i = 0; i < n; ++i) {
    const Vec3f a(where(rng), where(rng), where(rng));
    for (int k = 0; k < 3; ++k) {
      mesh.vertices.push_back(k == 0 ? a : Vec3f(a + Vec3f(offset(rng), offset(rng), offset(rng))));
    }
    mesh.triangles.emplace_back(3 * i, 3 * i + 1, 3 * i + 2);
  }
  return mesh;
}

}  // namespace reconplan::test
