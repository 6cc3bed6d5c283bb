#pragma once
// Small synthetic ground truths with known areas for the benchmark tests.
#include "reconplan/geometry/mesh.h"

namespace reconplan::test {

/// An axis-aligned box, 12 triangles, counter-clockwise seen from outside.
inline TriangleMesh box_mesh(const Vec3f& lo, const Vec3f& hi, bool with_bottom = true) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = with_bottom ? 0 : 1; f < 6; ++f) {
    const int* q = quads[f];
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

/// A square ground quad at z = 0 facing up.
inline TriangleMesh ground_quad(float half) {
  TriangleMesh m;
  m.vertices = {{-half, -half, 0}, {half, -half, 0}, {half, half, 0}, {-half, half, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

}  // namespace reconplan::test
