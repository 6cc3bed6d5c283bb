#pragma once
// Assembles a triangle mesh from planar polygonal faces (outer ring + holes, in 3D). Vertices are
// welded by position (1 mm grid), so faces that share an edge share its vertices and the result
// is watertight wherever the faces close up: an edge of one face must be an edge of exactly one
// other face, with no vertex of either lying inside the other's edge (no T-junctions).
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "reconplan/geometry/mesh.h"
#include "reconplan/scene/surface_kind.h"

namespace reconplan::scene {

/// A planar face. The rings may be given in either orientation: the face is oriented so that its
/// normal points along `outward` (the side of the solid's exterior).
struct PlanarFace {
  std::vector<Vec3d> outer;
  std::vector<std::vector<Vec3d>> holes;
  Vec3d outward = Vec3d::UnitZ();
  SurfaceKind kind = SurfaceKind::Wall;
  std::int32_t part = -1;  ///< building / overhang id (see UrbanScene::triangle_parts)
};

class FaceMeshBuilder {
 public:
  /// Triangulates and appends a face. Throws Error if it is not a planar polygon.
  void add(const PlanarFace& face);

  TriangleMesh& mesh() { return mesh_; }
  std::vector<SurfaceKind>& kinds() { return kinds_; }
  std::vector<std::int32_t>& parts() { return parts_; }

 private:
  std::uint32_t vertex(const Vec3d& p);

  struct KeyHash {
    std::size_t operator()(const Eigen::Matrix<std::int64_t, 3, 1>& k) const {
      return static_cast<std::size_t>(k.x() * 73856093LL ^ k.y() * 19349663LL ^ k.z() * 83492791LL);
    }
  };
  std::unordered_map<Eigen::Matrix<std::int64_t, 3, 1>, std::uint32_t, KeyHash> index_;
  TriangleMesh mesh_;
  std::vector<SurfaceKind> kinds_;
  std::vector<std::int32_t> parts_;
};

/// Outward normal of a planar ring by Newell's method (length = twice the area), for rings in
/// either orientation: the sign follows the ring's winding.
Vec3d newell_normal(const std::vector<Vec3d>& ring);

}  // namespace reconplan::scene
