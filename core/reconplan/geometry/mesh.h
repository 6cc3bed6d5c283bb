#pragma once
// Triangle mesh: the scene's ground truth, the proxy, and exported visualisations.
#include <cstdint>
#include <string>
#include <vector>

#include "reconplan/geometry/types.h"

namespace reconplan {

struct TriangleMesh {
  std::vector<Vec3f> vertices;
  std::vector<Vec3i> triangles;                  ///< counter-clockwise seen from outside
  std::vector<Eigen::Matrix<std::uint8_t, 3, 1>> vertex_colors;  ///< empty or one per vertex

  std::size_t num_vertices() const { return vertices.size(); }
  std::size_t num_triangles() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }
};

/// Append b to a (indices of b shifted).
void append_mesh(TriangleMesh& a, const TriangleMesh& b);
Box3f bounding_box(const TriangleMesh& mesh);
double surface_area(const TriangleMesh& mesh);
double triangle_area(const TriangleMesh& mesh, std::size_t triangle);
Vec3f triangle_normal(const TriangleMesh& mesh, std::size_t triangle);  ///< unit, zero if degenerate

/// Throws InputError naming the first problem (non-finite coordinate, index out of range,
/// degenerate triangle) and `what` (e.g. the file name) if the mesh is unusable.
void validate_mesh(const TriangleMesh& mesh, const std::string& what);

/// Every edge is shared by exactly two triangles with opposite orientation (an empty mesh is not
/// watertight).
bool is_watertight(const TriangleMesh& mesh);
/// Number of edges that are not shared by exactly two consistently oriented triangles.
std::size_t count_bad_edges(const TriangleMesh& mesh);

}  // namespace reconplan
