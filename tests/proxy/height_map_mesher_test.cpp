// The watertight 2.5D mesher: closedness on known shapes and random grids, volumes, flat
// simplification and the conservative surface height.
#include <random>

#include <gtest/gtest.h>

#include "reconplan/proxy/height_map_mesher.h"
#include "test_helpers.h"

namespace reconplan::proxy {
namespace {

HeightMap box_on_plane_grid() {
  HeightMap m(40, 30, 0.5, Vec2d(-10, -7.5), 0.0f);
  for (int j = 10; j < 20; ++j)
    for (int i = 12; i < 28; ++i) m.at(i, j) = 8.0f;
  return m;
}

double expected_volume(const HeightMap& m, double bottom) {
  double v = 0;
  for (float z : m.z) v += (z - bottom) * m.cell_size * m.cell_size;
  return v;
}

TEST(HeightMapMesher, BoxOnAPlaneIsClosedAndEnclosesTheColumns) {
  const HeightMap m = box_on_plane_grid();
  for (bool simplify : {false, true}) {
    const MeshedHeightMap r = mesh_height_map(m, {0.0, simplify});
    EXPECT_TRUE(is_watertight(r.mesh)) << "simplify=" << simplify;
    EXPECT_EQ(count_bad_edges(r.mesh), 0u);
    EXPECT_NO_THROW(validate_mesh(r.mesh, "proxy"));
    EXPECT_NEAR(testing::enclosed_volume(r.mesh), expected_volume(m, r.bottom_z), 1e-2);
    EXPECT_EQ(r.saddles_raised, 0u);
  }
}

TEST(HeightMapMesher, SimplificationMakesFlatAreasCheap) {
  const HeightMap m = box_on_plane_grid();
  const MeshedHeightMap full = mesh_height_map(m, {0.0, false});
  const MeshedHeightMap simple = mesh_height_map(m, {0.0, true});
  EXPECT_EQ(full.mesh.num_triangles(), full.triangles_unsimplified);
  EXPECT_EQ(simple.triangles_unsimplified, full.triangles_unsimplified);
  // 1200 cells = 2400 top triangles unsimplified; merged, the tops cost about their perimeters.
  EXPECT_LT(simple.mesh.num_triangles(), full.mesh.num_triangles() / 3);
  // Same surface: same volume and the same highest point.
  EXPECT_NEAR(testing::enclosed_volume(simple.mesh), testing::enclosed_volume(full.mesh), 1e-2);
  EXPECT_FLOAT_EQ(bounding_box(simple.mesh).max().z(), 8.0f);
}

TEST(HeightMapMesher, SimplificationMergesPlanarSlopes) {
  // A gable roof on flat ground: each roof side is a plane.
  HeightMap m(40, 30, 0.25, Vec2d::Zero(), 0.0f);
  for (int j = 8; j < 22; ++j)
    for (int i = 5; i < 35; ++i) m.at(i, j) = 6.0f + 0.2f * static_cast<float>(std::min(j - 8, 21 - j));
  const MeshedHeightMap full = mesh_height_map(m, {1.0, false});
  const MeshedHeightMap simple = mesh_height_map(m, {1.0, true});
  EXPECT_TRUE(is_watertight(simple.mesh));
  // Walls, sides and bottom do not change; the 420 roof cells alone would cost 840 top
  // triangles unmerged, so fewer than 630 for all tops means the slopes were merged.
  const std::size_t fixed = full.mesh.num_triangles() - 2 * m.num_cells();
  EXPECT_LT(simple.mesh.num_triangles() - fixed, 630u);
  EXPECT_NEAR(testing::enclosed_volume(simple.mesh), testing::enclosed_volume(full.mesh), 1e-2);
}

TEST(HeightMapMesher, RandomGridsAreAlwaysWatertight) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 400; ++trial) {
    const int w = 1 + rng() % 7, h = 1 + rng() % 7;
    HeightMap m(w, h, 0.5, Vec2d(3, -2));
    const float gx = static_cast<float>(rng() % 4) * 0.1f, gy = static_cast<float>(rng() % 3) * 0.1f;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const int mode = trial % 3;
        m.at(i, j) = mode == 0   ? static_cast<float>(rng() % 4)
                     : mode == 1 ? static_cast<float>(rng() % 100) / 37.0f
                                 : (rng() % 6 == 0 ? static_cast<float>(rng() % 5) : gx * i + gy * j);  // planes + bumps
      }
    for (double tau : {0.0, 0.4, 1.5})
      for (bool simplify : {false, true}) {
        const MeshedHeightMap r = mesh_height_map(m, {tau, simplify});
        ASSERT_EQ(count_bad_edges(r.mesh), 0u) << "trial " << trial << " tau " << tau << " simplify " << simplify;
        ASSERT_NO_THROW(validate_mesh(r.mesh, "proxy"));
        // Every vertex lies at or below the conservative height of the cells around it.
        for (const Vec3f& v : r.mesh.vertices) {
          const int i = std::clamp(m.column_of(v.x() - 1e-4), 0, w - 1), j = std::clamp(m.row_of(v.y() - 1e-4), 0, h - 1);
          const int i2 = std::clamp(m.column_of(v.x() + 1e-4), 0, w - 1), j2 = std::clamp(m.row_of(v.y() + 1e-4), 0, h - 1);
          const float bound = std::max({r.surface_max.at(i, j), r.surface_max.at(i2, j), r.surface_max.at(i, j2),
                                        r.surface_max.at(i2, j2)});
          ASSERT_LE(v.z(), bound + 1e-5f);
        }
      }
  }
}

TEST(HeightMapMesher, SaddlesAreRaisedNotLeftOpen) {
  // A checkerboard is all saddles.
  HeightMap m(6, 6, 1.0, Vec2d::Zero());
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) m.at(i, j) = ((i + j) % 2) ? 10.0f : 0.0f;
  const MeshedHeightMap r = mesh_height_map(m, {0.5, true});
  EXPECT_GT(r.saddles_raised, 0u);
  EXPECT_TRUE(is_watertight(r.mesh));
  // Raising only grows the proxy.
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) EXPECT_GE(r.surface_max.at(i, j), m.at(i, j));
}

TEST(HeightMapMesher, SlopesBelowTheDiscontinuityStaySmooth) {
  // A 30° ramp: with a wall threshold above the step per cell there are no vertical walls inside.
  HeightMap m(20, 4, 0.25, Vec2d::Zero());
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 20; ++i) m.at(i, j) = static_cast<float>(i * 0.25 * std::tan(M_PI / 6));
  const MeshedHeightMap smooth = mesh_height_map(m, {0.5, true});
  const MeshedHeightMap stairs = mesh_height_map(m, {0.0, true});
  EXPECT_TRUE(is_watertight(smooth.mesh));
  EXPECT_TRUE(is_watertight(stairs.mesh));
  std::size_t vertical_smooth = 0, vertical_stairs = 0;
  for (std::size_t t = 0; t < smooth.mesh.num_triangles(); ++t)
    vertical_smooth += std::abs(triangle_normal(smooth.mesh, t).x()) > 0.99f;
  for (std::size_t t = 0; t < stairs.mesh.num_triangles(); ++t)
    vertical_stairs += std::abs(triangle_normal(stairs.mesh, t).x()) > 0.99f;
  EXPECT_EQ(vertical_smooth, 16u);  // only the west and east border walls: 2 × 4 rows × 2 triangles
  EXPECT_GT(vertical_stairs, 40u);  // a step wall between every pair of columns
}

TEST(HeightMapMesher, RejectsHolesAndEmptyGrids) {
  HeightMap m(3, 3, 1.0, Vec2d::Zero(), 1.0f);
  m.at(1, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(mesh_height_map(m), InputError);
  EXPECT_THROW(mesh_height_map(HeightMap()), InputError);
}

}  // namespace
}  // namespace reconplan::proxy
