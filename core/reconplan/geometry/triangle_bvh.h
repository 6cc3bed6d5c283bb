#pragma once
// A compact CPU bounding volume hierarchy over a triangle mesh for the core's own geometric
// queries (airspace distances, reconstruction accuracy, segment tests), on the tree of
// geometry/sah_bvh.h. The backends have their own structures for the engine's visibility work
// (Embree; the cuda backend lays the same SAH tree out for its kernels).
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "reconplan/geometry/mesh.h"
#include "reconplan/geometry/sah_bvh.h"

namespace reconplan {

class TriangleBvh {
 public:
  /// Copies the geometry; the mesh need not outlive the BVH. Builds with SAH binning.
  explicit TriangleBvh(const TriangleMesh& mesh);

  struct ClosestPoint {
    Vec3d point = Vec3d::Zero();
    double distance = std::numeric_limits<double>::infinity();
    std::uint32_t triangle = 0;
  };
  /// Closest point on the surface; distance = +inf if nothing lies within max_distance.
  ClosestPoint closest_point(const Vec3d& p,
                             double max_distance = std::numeric_limits<double>::infinity()) const;

  struct RayHit {
    double t = 0.0;
    std::uint32_t triangle = 0;
    double u = 0.0, v = 0.0;  ///< barycentrics of vertices 1 and 2
  };
  /// Closest hit of origin + t·direction with t in [t_min, t_max].
  std::optional<RayHit> intersect(const Vec3d& origin, const Vec3d& direction, double t_min = 0.0,
                                  double t_max = std::numeric_limits<double>::infinity()) const;
  /// True if the closed segment a-b touches any triangle.
  bool segment_intersects(const Vec3d& a, const Vec3d& b) const;

  std::size_t num_triangles() const { return triangles_.size(); }

 private:
  using Node = SahBvhNode;
  std::vector<Vec3f> vertices_;
  std::vector<Vec3i> triangles_;   ///< reordered; original ids in ids_
  std::vector<std::uint32_t> ids_;
  std::vector<Node> nodes_;
};

}  // namespace reconplan
