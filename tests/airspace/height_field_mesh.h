#pragma once
// A terrain test mesh: the height field z = f(x, y) on an nx × ny grid of nodes, two triangles per
// cell, upward-facing.
#include <functional>

#include "reconplan/geometry/mesh.h"

namespace reconplan::test {

inline TriangleMesh height_field_mesh(int nx, int ny, float spacing, const std::function<float(float, float)>& f) {
  TriangleMesh m;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.vertices.emplace_back(i * spacing, j * spacing, f(i * spacing, j * spacing));
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i;
      m.triangles.emplace_back(a, a + 1, a + nx + 1);
      m.triangles.emplace_back(a, a + nx + 1, a + nx);
    }
  return m;
}

}  // namespace reconplan::test
