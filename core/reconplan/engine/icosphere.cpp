#include "reconplan/engine/icosphere.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "reconplan/util/error.h"

namespace reconplan {

namespace {

// The icosahedron with vertices at the poles and two rings of five at z = ±1/√5.
void icosahedron(std::vector<Vec3f>& vertices, std::vector<std::array<std::uint32_t, 3>>& faces) {
  const double z = 1.0 / std::sqrt(5.0), r = 2.0 / std::sqrt(5.0);
  vertices.push_back(Vec3f(0, 0, 1));
  for (int k = 0; k < 5; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 5.0;
    vertices.push_back(Vec3d(r * std::cos(a), r * std::sin(a), z).cast<float>());
  }
  for (int k = 0; k < 5; ++k) {
    const double a = 2.0 * std::numbers::pi * (k + 0.5) / 5.0;
    vertices.push_back(Vec3d(r * std::cos(a), r * std::sin(a), -z).cast<float>());
  }
  vertices.push_back(Vec3f(0, 0, -1));
  for (std::uint32_t k = 0; k < 5; ++k) {
    const std::uint32_t u0 = 1 + k, u1 = 1 + (k + 1) % 5, l0 = 6 + k, l1 = 6 + (k + 1) % 5;
    faces.push_back({0, u0, u1});
    faces.push_back({u0, l0, u1});
    faces.push_back({u1, l0, l1});
    faces.push_back({11, l1, l0});
  }
}

}  // namespace

Icosphere::Icosphere(int subdivisions) : subdivisions_(subdivisions) {
  if (subdivisions < 0 || subdivisions > 7) {
    throw ConfigError("engine.histogram_subdivisions = " + std::to_string(subdivisions) +
                      " is out of range: use 0..7 (3 gives 642 bins about 8 degrees apart)");
  }
  std::vector<std::array<std::uint32_t, 3>> faces;
  icosahedron(vertices_, faces);
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      const Vec3f m = (vertices_[a] + vertices_[b]).normalized();
      vertices_.push_back(m);
      const auto id = static_cast<std::uint32_t>(vertices_.size() - 1);
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    next.reserve(faces.size() * 4);
    for (const auto& f : faces) {
      const std::uint32_t a = mid(f[0], f[1]), b = mid(f[1], f[2]), c = mid(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({a, f[1], b});
      next.push_back({c, b, f[2]});
      next.push_back({a, b, c});
    }
    faces.swap(next);
  }
  std::vector<std::vector<std::uint32_t>> adjacent(vertices_.size());
  for (const auto& f : faces) {
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = f[e], b = f[(e + 1) % 3];
      auto& na = adjacent[a];
      if (std::find(na.begin(), na.end(), b) == na.end()) na.push_back(b);
      auto& nb = adjacent[b];
      if (std::find(nb.begin(), nb.end(), a) == nb.end()) nb.push_back(a);
    }
  }
  neighbour_offset_.push_back(0);
  for (auto& n : adjacent) {
    std::sort(n.begin(), n.end());
    neighbours_.insert(neighbours_.end(), n.begin(), n.end());
    neighbour_offset_.push_back(static_cast<std::uint32_t>(neighbours_.size()));
  }

  // Bin radius: the farthest point of a Voronoi cell is a circumcentre of a triangle.
  for (const auto& f : faces) {
    const Vec3f& a = vertices_[f[0]];
    const Vec3f c = (vertices_[f[1]] - a).cross(vertices_[f[2]] - a).normalized();
    const Vec3f centre = c.dot(a) < 0 ? Vec3f(-c) : c;
    bin_radius_ = std::max(bin_radius_, std::acos(std::clamp(double(centre.dot(a)), -1.0, 1.0)));
  }

  // Start table: brute-force nearest vertex for each cell centre.
  table_az_ = 8 << subdivisions;
  table_z_ = 4 << subdivisions;
  table_.resize(static_cast<std::size_t>(table_az_) * table_z_);
  for (int iz = 0; iz < table_z_; ++iz) {
    const double zc = -1.0 + 2.0 * (iz + 0.5) / table_z_;
    const double rc = std::sqrt(std::max(0.0, 1.0 - zc * zc));
    for (int ia = 0; ia < table_az_; ++ia) {
      const double a = -std::numbers::pi + 2.0 * std::numbers::pi * (ia + 0.5) / table_az_;
      const Vec3f d = Vec3d(rc * std::cos(a), rc * std::sin(a), zc).cast<float>();
      std::uint32_t best = 0;
      float best_dot = -2.0f;
      for (std::uint32_t v = 0; v < vertices_.size(); ++v) {
        const float dot = vertices_[v].dot(d);
        if (dot > best_dot) best_dot = dot, best = v;
      }
      table_[static_cast<std::size_t>(iz) * table_az_ + ia] = best;
    }
  }
  // Cube map for bin(): the exact nearest vertex of every cell centre.
  cube_.resize(6 * kCubeCells * kCubeCells);
  for (int face = 0; face < 6; ++face) {
    for (int iv = 0; iv < kCubeCells; ++iv) {
      for (int iu = 0; iu < kCubeCells; ++iu) {
        const float u = -1.0f + 2.0f * (iu + 0.5f) / kCubeCells, v = -1.0f + 2.0f * (iv + 0.5f) / kCubeCells;
        const float sign = face % 2 == 0 ? 1.0f : -1.0f;
        Vec3f d;
        if (face < 2) d = Vec3f(sign, u, v);
        else if (face < 4) d = Vec3f(u, sign, v);
        else d = Vec3f(u, v, sign);
        cube_[(face * kCubeCells + iv) * kCubeCells + iu] = nearest(d.x(), d.y(), d.z());
      }
    }
  }
}

std::uint32_t Icosphere::table_start(float x, float y, float z) const {
  const float inv = 1.0f / std::sqrt(x * x + y * y + z * z);
  const float zn = z * inv;
  int iz = static_cast<int>((zn + 1.0f) * 0.5f * table_z_);
  iz = std::clamp(iz, 0, table_z_ - 1);
  const float a = std::atan2(y, x);
  int ia = static_cast<int>((a + std::numbers::pi_v<float>) / (2.0f * std::numbers::pi_v<float>) * table_az_);
  ia = std::clamp(ia, 0, table_az_ - 1);
  return table_[static_cast<std::size_t>(iz) * table_az_ + ia];
}

std::uint32_t Icosphere::nearest(float x, float y, float z) const {
  std::uint32_t v = table_start(x, y, z);
  float best = vertices_[v].x() * x + vertices_[v].y() * y + vertices_[v].z() * z;
  for (;;) {
    std::uint32_t next = v;
    for (std::uint32_t n : neighbours(v)) {
      const float dot = vertices_[n].x() * x + vertices_[n].y() * y + vertices_[n].z() * z;
      if (dot > best) best = dot, next = n;
    }
    if (next == v) return v;
    v = next;
  }
}

}  // namespace reconplan
