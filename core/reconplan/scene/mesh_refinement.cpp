#include "reconplan/scene/mesh_refinement.h"

#include <algorithm>
#include <array>
#include <unordered_map>

#include "reconplan/util/error.h"

namespace reconplan::scene {
namespace {

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
  return lo << 32 | hi;
}

}  // namespace

std::vector<std::uint32_t> refine_mesh_to_edge_length(TriangleMesh& mesh, double max_edge_m) {
  if (!(max_edge_m > 0.0)) throw Error("mesh refinement: the maximum edge length must be > 0");
  if (!mesh.vertex_colors.empty()) throw Error("mesh refinement: meshes with vertex colours are not supported");
  std::vector<std::uint32_t> origin(mesh.triangles.size());
  for (std::size_t i = 0; i < origin.size(); ++i) origin[i] = static_cast<std::uint32_t>(i);
  const double max_sq = max_edge_m * max_edge_m;
  auto length_sq = [&](int a, int b) {
    return (mesh.vertices[static_cast<std::size_t>(a)] - mesh.vertices[static_cast<std::size_t>(b)]).squaredNorm();
  };

  while (true) {
    // Mark the longest edge of every triangle that is too long; a marked edge is split in both of
    // its triangles, which keeps the mesh conforming.
    std::unordered_map<std::uint64_t, int> midpoint;
    midpoint.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
      int best = 0;
      double best_len = -1.0;
      for (int k = 0; k < 3; ++k) {
        const double len = length_sq(t[k], t[(k + 1) % 3]);
        if (len > best_len) best_len = len, best = k;
      }
      if (best_len > max_sq) midpoint.emplace(edge_key(t[best], t[(best + 1) % 3]), -1);
    }
    if (midpoint.empty()) return origin;
    for (const auto& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        auto it = midpoint.find(edge_key(t[k], t[(k + 1) % 3]));
        if (it == midpoint.end() || it->second >= 0) continue;
        it->second = static_cast<int>(mesh.vertices.size());
        const Vec3f a = mesh.vertices[static_cast<std::size_t>(t[k])];
        const Vec3f b = mesh.vertices[static_cast<std::size_t>(t[(k + 1) % 3])];
        mesh.vertices.push_back(0.5f * (a + b));
      }
    }

    std::vector<Vec3i> triangles;
    std::vector<std::uint32_t> new_origin;
    triangles.reserve(mesh.triangles.size() * 2);
    new_origin.reserve(mesh.triangles.size() * 2);
    auto emit = [&](int a, int b, int c, std::uint32_t from) {
      triangles.emplace_back(a, b, c);
      new_origin.push_back(from);
    };
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      const Vec3i& t = mesh.triangles[i];
      std::array<int, 3> mid{};
      int marked = 0;
      for (int k = 0; k < 3; ++k) {
        auto it = midpoint.find(edge_key(t[k], t[(k + 1) % 3]));
        mid[static_cast<std::size_t>(k)] = it == midpoint.end() ? -1 : it->second;
        marked += mid[static_cast<std::size_t>(k)] >= 0;
      }
      const std::uint32_t from = origin[i];
      if (marked == 0) {
        emit(t[0], t[1], t[2], from);
      } else if (marked == 3) {
        emit(t[0], mid[0], mid[2], from);
        emit(mid[0], t[1], mid[1], from);
        emit(mid[2], mid[1], t[2], from);
        emit(mid[0], mid[1], mid[2], from);
      } else {
        // Rotate so that edge 0 (v0-v1) is split and, with two splits, edge 1 (v1-v2) is too.
        int r = 0;
        if (marked == 1) {
          while (mid[static_cast<std::size_t>(r)] < 0) ++r;
        } else {
          while (!(mid[static_cast<std::size_t>(r)] >= 0 && mid[static_cast<std::size_t>((r + 1) % 3)] >= 0)) ++r;
        }
        const int v0 = t[r], v1 = t[(r + 1) % 3], v2 = t[(r + 2) % 3];
        const int m01 = mid[static_cast<std::size_t>(r)];
        if (marked == 1) {
          emit(v0, m01, v2, from);
          emit(m01, v1, v2, from);
        } else {
          const int m12 = mid[static_cast<std::size_t>((r + 1) % 3)];
          emit(m01, v1, m12, from);
          if (length_sq(v0, m12) < length_sq(m01, v2)) {
            emit(v0, m01, m12, from);
            emit(v0, m12, v2, from);
          } else {
            emit(v0, m01, v2, from);
            emit(m01, m12, v2, from);
          }
        }
      }
    }
    mesh.triangles = std::move(triangles);
    origin = std::move(new_origin);
  }
}

}  // namespace reconplan::scene
