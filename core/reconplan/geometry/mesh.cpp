#include "reconplan/geometry/mesh.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

// Twice the triangle area vector in double, so that thin float triangles keep their precision.
Eigen::Vector3d doubled_area_vector(const TriangleMesh& mesh, std::size_t triangle) {
  const Vec3i& t = mesh.triangles[triangle];
  const Vec3d a = mesh.vertices[t[0]].cast<double>();
  const Vec3d b = mesh.vertices[t[1]].cast<double>();
  const Vec3d c = mesh.vertices[t[2]].cast<double>();
  return (b - a).cross(c - a);
}

// A triangle is degenerate when its area is negligible against its longest edge (the relative
// threshold is far below float resolution for any usable triangle, but catches collinear vertices).
bool is_degenerate(const TriangleMesh& mesh, std::size_t triangle) {
  const Vec3i& t = mesh.triangles[triangle];
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Vec3d a = mesh.vertices[t[0]].cast<double>();
  const Vec3d b = mesh.vertices[t[1]].cast<double>();
  const Vec3d c = mesh.vertices[t[2]].cast<double>();
  const double longest2 =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  const double doubled_area = (b - a).cross(c - a).norm();
  return !(doubled_area > 1e-12 * longest2);
}

}  // namespace

void append_mesh(TriangleMesh& a, const TriangleMesh& b) {
  const auto offset = static_cast<int>(a.vertices.size());
  // Keep the invariant "no colours or one per vertex": a neutral grey fills the side without.
  const bool colored = !a.vertex_colors.empty() || !b.vertex_colors.empty();
  const Eigen::Matrix<std::uint8_t, 3, 1> grey(200, 200, 200);
  if (colored && a.vertex_colors.empty()) a.vertex_colors.assign(a.vertices.size(), grey);
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  if (colored) {
    if (b.vertex_colors.empty()) {
      a.vertex_colors.resize(a.vertices.size(), grey);
    } else {
      a.vertex_colors.insert(a.vertex_colors.end(), b.vertex_colors.begin(), b.vertex_colors.end());
    }
  }
  a.triangles.reserve(a.triangles.size() + b.triangles.size());
  for (const Vec3i& t : b.triangles) a.triangles.push_back(t + Vec3i::Constant(offset));
}

Box3f bounding_box(const TriangleMesh& mesh) {
  Box3f box;  // empty
  for (const Vec3f& v : mesh.vertices) box.extend(v);
  return box;
}

double triangle_area(const TriangleMesh& mesh, std::size_t triangle) {
  return 0.5 * doubled_area_vector(mesh, triangle).norm();
}

double surface_area(const TriangleMesh& mesh) {
  double area = 0.0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) area += triangle_area(mesh, i);
  return area;
}

Vec3f triangle_normal(const TriangleMesh& mesh, std::size_t triangle) {
  if (is_degenerate(mesh, triangle)) return Vec3f::Zero();
  return doubled_area_vector(mesh, triangle).normalized().cast<float>();
}

void validate_mesh(const TriangleMesh& mesh, const std::string& what) {
  const auto fail = [&](const std::string& message) {
    throw InputError(what + ": " + message);
  };
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      std::ostringstream s;
      s << "vertex " << i << " has a non-finite coordinate (" << mesh.vertices[i].transpose()
        << "); remove or repair it";
      fail(s.str());
    }
  }
  if (!mesh.vertex_colors.empty() && mesh.vertex_colors.size() != mesh.vertices.size()) {
    fail(std::to_string(mesh.vertex_colors.size()) + " vertex colours for " +
         std::to_string(mesh.vertices.size()) + " vertices; give one colour per vertex or none");
  }
  const auto n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const long long index = mesh.triangles[i][k];
      if (index < 0 || index >= n) {
        fail("triangle " + std::to_string(i) + " has vertex index " + std::to_string(index) +
             " out of range (the mesh has " + std::to_string(n) + " vertices, valid 0.." +
             std::to_string(n - 1) + ")");
      }
    }
    if (is_degenerate(mesh, i)) {
      const Vec3i& t = mesh.triangles[i];
      fail("triangle " + std::to_string(i) + " (vertices " + std::to_string(t[0]) + ", " +
           std::to_string(t[1]) + ", " + std::to_string(t[2]) +
           ") is degenerate (zero area); remove it or merge its vertices");
    }
  }
}

std::size_t count_bad_edges(const TriangleMesh& mesh) {
  // Each directed half-edge a→b becomes a key of its undirected edge plus its direction. Sorting the
  // keys groups the uses of every edge; a good edge has exactly two uses in opposite directions.
  struct HalfEdge {
    std::uint64_t edge;
    bool forward;  // a < b
    bool operator<(const HalfEdge& o) const {
      return edge != o.edge ? edge < o.edge : forward < o.forward;
    }
  };
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * mesh.triangles.size());
  for (const Vec3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(t[k]);
      const auto b = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
      half_edges.push_back({(hi << 32) | lo, a < b});
    }
  }
  std::sort(half_edges.begin(), half_edges.end());
  std::size_t bad = 0;
  for (std::size_t i = 0; i < half_edges.size();) {
    std::size_t j = i;
    while (j < half_edges.size() && half_edges[j].edge == half_edges[i].edge) ++j;
    const bool self_loop = (half_edges[i].edge >> 32) == (half_edges[i].edge & 0xffffffffu);
    const bool paired = j - i == 2 && half_edges[i].forward != half_edges[i + 1].forward;
    if (self_loop || !paired) ++bad;
    i = j;
  }
  return bad;
}

bool is_watertight(const TriangleMesh& mesh) {
  // An empty mesh encloses nothing: not watertight (a generator that produced nothing must fail).
  return !mesh.empty() && count_bad_edges(mesh) == 0;
}

}  // namespace reconplan
