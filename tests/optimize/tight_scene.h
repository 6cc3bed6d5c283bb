#pragma once
// A small hand-made city block with tight spaces for airspace and optimizer tests: a square
// ground quad and four 20 m tall boxes separated by 8 m gaps (with a 2.5 m minimum distance only
// 3 m wide corridors stay flyable between them).
#include <array>

#include "reconplan/geometry/mesh.h"

namespace reconplan::test {

/// An axis-aligned box, triangles counter-clockwise seen from outside.
inline TriangleMesh box_mesh(const Vec3f& lo, const Vec3f& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  }
  const std::array<Vec3i, 12> t = {Vec3i(0, 2, 1), Vec3i(1, 2, 3),   // bottom (-z)
                                   Vec3i(4, 5, 6), Vec3i(5, 7, 6),   // top (+z)
                                   Vec3i(0, 1, 4), Vec3i(1, 5, 4),   // front (-y)
                                   Vec3i(2, 6, 3), Vec3i(3, 6, 7),   // back (+y)
                                   Vec3i(0, 4, 2), Vec3i(2, 4, 6),   // left (-x)
                                   Vec3i(1, 3, 5), Vec3i(3, 7, 5)};  // right (+x)
  m.triangles.assign(t.begin(), t.end());
  return m;
}

/// A square ground quad at z = 0 facing up.
inline TriangleMesh ground_mesh(float lo, float hi) {
  TriangleMesh m;
  m.vertices = {Vec3f(lo, lo, 0), Vec3f(hi, lo, 0), Vec3f(lo, hi, 0), Vec3f(hi, hi, 0)};
  m.triangles = {Vec3i(0, 1, 2), Vec3i(1, 3, 2)};
  return m;
}

/// Ground [0, size]² and four 16 × 16 × 20 m boxes starting at `origin` (x and y) with 8 m gaps:
/// by default [10, 26]² etc., streets x, y ∈ [26, 34].
inline TriangleMesh tight_block(float size = 60.0f, float origin = 10.0f) {
  TriangleMesh m = ground_mesh(0.0f, size);
  for (float x : {origin, origin + 24.0f})
    for (float y : {origin, origin + 24.0f})
      append_mesh(m, box_mesh(Vec3f(x, y, 0.0f), Vec3f(x + 16.0f, y + 16.0f, 20.0f)));
  return m;
}

}  // namespace reconplan::test
