#include "reconplan/geometry/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reconplan/util/error.h"
#include "test_meshes.h"

namespace reconplan {
namespace {

std::string validation_message(const TriangleMesh& mesh) {
  try {
    validate_mesh(mesh, "mesh.ply");
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(Mesh, CubeAreaBoundingBoxAndOutwardNormals) {
  const TriangleMesh cube = test::make_box(Vec3f(1, 2, 3), Vec3f(3, 5, 7));  // 2 × 3 × 4
  EXPECT_NEAR(surface_area(cube), 2 * (2 * 3 + 3 * 4 + 4 * 2), 1e-9);
  EXPECT_NEAR(triangle_area(cube, 0), 0.5 * 2 * 3, 1e-9);  // bottom face triangle
  const Box3f box = bounding_box(cube);
  EXPECT_EQ(box.min(), Vec3f(1, 2, 3));
  EXPECT_EQ(box.max(), Vec3f(3, 5, 7));
  const Vec3f center = box.center();
  for (std::size_t i = 0; i < cube.num_triangles(); ++i) {
    const Vec3f n = triangle_normal(cube, i);
    EXPECT_NEAR(n.norm(), 1.0f, 1e-6f);
    const Vec3i& t = cube.triangles[i];
    const Vec3f centroid = (cube.vertices[t[0]] + cube.vertices[t[1]] + cube.vertices[t[2]]) / 3.0f;
    EXPECT_GT(n.dot(centroid - center), 0.0f) << "triangle " << i << " faces inwards";
    EXPECT_NEAR(std::abs(n.x()) + std::abs(n.y()) + std::abs(n.z()), 1.0f, 1e-6f);  // axis aligned
  }
  EXPECT_EQ(triangle_normal(cube, 0), Vec3f(0, 0, -1));
  EXPECT_EQ(triangle_normal(cube, 2), Vec3f(0, 0, 1));
}

TEST(Mesh, EmptyMeshHasEmptyBoxAndNoArea) {
  const TriangleMesh empty;
  EXPECT_TRUE(bounding_box(empty).isEmpty());
  EXPECT_EQ(surface_area(empty), 0.0);
  EXPECT_FALSE(is_watertight(empty));
}

TEST(Mesh, DegenerateTriangleHasZeroNormal) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3f(0, 0, 0), Vec3f(1, 1, 1), Vec3f(2, 2, 2)};  // collinear
  mesh.triangles = {Vec3i(0, 1, 2)};
  EXPECT_EQ(triangle_normal(mesh, 0), Vec3f::Zero());
  EXPECT_NEAR(triangle_area(mesh, 0), 0.0, 1e-12);
}

TEST(Mesh, ClosedCubeIsWatertightButOpenOrFlippedIsNot) {
  TriangleMesh cube = test::make_unit_cube();
  EXPECT_TRUE(is_watertight(cube));
  EXPECT_EQ(count_bad_edges(cube), 0u);

  TriangleMesh open = cube;
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 2);  // remove bottom face
  EXPECT_FALSE(is_watertight(open));
  EXPECT_EQ(count_bad_edges(open), 4u);  // the four edges around the hole

  TriangleMesh flipped = cube;
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);  // one triangle wound the wrong way
  EXPECT_FALSE(is_watertight(flipped));
  EXPECT_EQ(count_bad_edges(flipped), 3u);

  TriangleMesh doubled = cube;  // a face used twice: its edges have 3 or 4 uses
  doubled.triangles.push_back(cube.triangles[0]);
  EXPECT_FALSE(is_watertight(doubled));
}

TEST(Mesh, AppendShiftsIndicesAndKeepsColoursPerVertex) {
  TriangleMesh a = test::make_unit_cube();
  TriangleMesh b = test::make_box(Vec3f(2, 0, 0), Vec3f(3, 1, 1));
  b.vertex_colors.assign(b.num_vertices(), Eigen::Matrix<std::uint8_t, 3, 1>(255, 0, 0));
  append_mesh(a, b);
  EXPECT_EQ(a.num_vertices(), 16u);
  EXPECT_EQ(a.num_triangles(), 24u);
  EXPECT_EQ(a.triangles[12], b.triangles[0] + Vec3i::Constant(8));
  ASSERT_EQ(a.vertex_colors.size(), 16u);
  EXPECT_EQ(a.vertex_colors[15], (Eigen::Matrix<std::uint8_t, 3, 1>(255, 0, 0)));
  EXPECT_TRUE(is_watertight(a));  // two disjoint closed boxes
  EXPECT_NEAR(surface_area(a), 12.0, 1e-9);
  validate_mesh(a, "appended");
}

TEST(Mesh, ValidateNamesEachProblem) {
  const TriangleMesh cube = test::make_unit_cube();
  EXPECT_EQ(validation_message(cube), "");

  TriangleMesh nan = cube;
  nan.vertices[5].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(validation_message(nan).find("mesh.ply: vertex 5 has a non-finite coordinate"),
            std::string::npos)
      << validation_message(nan);

  TriangleMesh out_of_range = cube;
  out_of_range.triangles[7] = Vec3i(0, 1, 8);
  const std::string range = validation_message(out_of_range);
  EXPECT_NE(range.find("triangle 7 has vertex index 8 out of range"), std::string::npos) << range;

  TriangleMesh negative = cube;
  negative.triangles[2][0] = -1;
  EXPECT_NE(validation_message(negative).find("vertex index -1"), std::string::npos);

  TriangleMesh degenerate = cube;
  degenerate.triangles[4] = Vec3i(3, 3, 1);
  EXPECT_NE(validation_message(degenerate).find("triangle 4 (vertices 3, 3, 1) is degenerate"),
            std::string::npos);

  TriangleMesh collinear = cube;
  collinear.vertices.push_back(Vec3f(0.5f, 0, 0));  // on the edge between vertices 0 and 1
  collinear.triangles.push_back(Vec3i(0, 8, 1));
  EXPECT_NE(validation_message(collinear).find("degenerate"), std::string::npos);

  TriangleMesh colours = cube;
  colours.vertex_colors.resize(3);
  EXPECT_NE(validation_message(colours).find("3 vertex colours for 8 vertices"), std::string::npos);
}

}  // namespace
}  // namespace reconplan
