#include "reconplan/scene/mesh_refinement.h"

#include <gtest/gtest.h>

#include "reconplan/scene/face_mesh_builder.h"
#include "reconplan/util/error.h"

namespace reconplan::scene {
namespace {

/// A closed 4 × 3 × 2 box from six faces; its top carries a label of its own.
FaceMeshBuilder box_faces() {
  FaceMeshBuilder b;
  const double x = 4, y = 3, z = 2;
  b.add({{{0, 0, 0}, {x, 0, 0}, {x, y, 0}, {0, y, 0}}, {}, -Vec3d::UnitZ(), SurfaceKind::Ground, 0});
  b.add({{{0, 0, z}, {x, 0, z}, {x, y, z}, {0, y, z}}, {}, Vec3d::UnitZ(), SurfaceKind::Roof, 1});
  b.add({{{0, 0, 0}, {x, 0, 0}, {x, 0, z}, {0, 0, z}}, {}, -Vec3d::UnitY(), SurfaceKind::Wall, 0});
  b.add({{{0, y, 0}, {x, y, 0}, {x, y, z}, {0, y, z}}, {}, Vec3d::UnitY(), SurfaceKind::Wall, 0});
  b.add({{{0, 0, 0}, {0, y, 0}, {0, y, z}, {0, 0, z}}, {}, -Vec3d::UnitX(), SurfaceKind::Wall, 0});
  b.add({{{x, 0, 0}, {x, y, 0}, {x, y, z}, {x, 0, z}}, {}, Vec3d::UnitX(), SurfaceKind::Wall, 0});
  return b;
}

TEST(MeshRefinement, KeepsBoxWatertightAndCarriesLabels) {
  FaceMeshBuilder b = box_faces();
  TriangleMesh mesh = b.mesh();
  ASSERT_TRUE(is_watertight(mesh));
  const double area = surface_area(mesh);
  std::vector<SurfaceKind> kinds = b.kinds();
  std::vector<std::int32_t> parts = b.parts();
  refine_to_edge_length(mesh, 0.3, kinds, parts);

  EXPECT_GT(mesh.num_triangles(), 500u);
  EXPECT_EQ(count_bad_edges(mesh), 0u);
  EXPECT_NEAR(surface_area(mesh), area, 1e-3);
  ASSERT_EQ(kinds.size(), mesh.num_triangles());
  ASSERT_EQ(parts.size(), mesh.num_triangles());
  double roof_area = 0.0;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const float len = (mesh.vertices[static_cast<std::size_t>(mesh.triangles[t][k])] -
                         mesh.vertices[static_cast<std::size_t>(mesh.triangles[t][(k + 1) % 3])]).norm();
      EXPECT_LE(len, 0.3f + 1e-5f);
    }
    if (kinds[t] == SurfaceKind::Roof) {
      roof_area += triangle_area(mesh, t);
      EXPECT_EQ(parts[t], 1);
      EXPECT_GT(triangle_normal(mesh, t).z(), 0.99f);
    }
  }
  EXPECT_NEAR(roof_area, 12.0, 1e-3);
}

TEST(MeshRefinement, RejectsNonPositiveLength) {
  TriangleMesh mesh = box_faces().mesh();
  EXPECT_THROW(refine_mesh_to_edge_length(mesh, 0.0), Error);
}

}  // namespace
}  // namespace reconplan::scene
