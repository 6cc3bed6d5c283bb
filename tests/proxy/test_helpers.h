#pragma once
// Shared helpers of the proxy tests: brute-force references and scratch files.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "reconplan/geometry/mesh.h"
#include "reconplan/proxy/height_map.h"
#include "reconplan/util/error.h"

namespace reconplan::proxy::testing {

/// Exact distance from p to the solid under a piecewise-constant height field (the union of the
/// columns square_k × (−∞, h_k]), by visiting every cell.
inline double distance_to_height_field(const HeightMap& map, const Vec3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (int j = 0; j < map.height; ++j)
    for (int i = 0; i < map.width; ++i) {
      const double x0 = map.origin.x() + i * map.cell_size, y0 = map.origin.y() + j * map.cell_size;
      const double dx = std::max({x0 - p.x(), 0.0, p.x() - (x0 + map.cell_size)});
      const double dy = std::max({y0 - p.y(), 0.0, p.y() - (y0 + map.cell_size)});
      const double dz = std::max(0.0, p.z() - map.at(i, j));
      best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  return best;
}

/// Signed volume enclosed by a closed mesh (divergence theorem); positive for outward faces.
inline double enclosed_volume(const TriangleMesh& mesh) {
  double v = 0;
  for (const Vec3i& t : mesh.triangles) {
    const Vec3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                c = mesh.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

/// A fresh scratch directory per test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("reconplan_proxy_" + std::string(info->test_suite_name()) + "_" + info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  std::filesystem::path file(const std::string& name) const { return path_ / name; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
    return path_ / name;
  }

 private:
  std::filesystem::path path_;
};

/// A box of size (sx, sy, sz) standing on a square ground plane of side `ground` at z = 0, both
/// centred at the origin, as a closed box plus a two-triangle plane.
inline TriangleMesh box_on_plane(double sx, double sy, double sz, double ground) {
  TriangleMesh m;
  const float hx = float(sx / 2), hy = float(sy / 2), h = float(sz), g = float(ground / 2);
  for (int k = 0; k < 8; ++k) m.vertices.emplace_back((k & 1) ? hx : -hx, (k & 2) ? hy : -hy, (k & 4) ? h : 0.f);
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  const int b = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(-g, -g, 0.f);
  m.vertices.emplace_back(g, -g, 0.f);
  m.vertices.emplace_back(g, g, 0.f);
  m.vertices.emplace_back(-g, g, 0.f);
  m.triangles.emplace_back(b, b + 1, b + 2);
  m.triangles.emplace_back(b, b + 2, b + 3);
  return m;
}

}  // namespace reconplan::proxy::testing
