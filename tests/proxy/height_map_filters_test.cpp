// Median filter, hole filling, coarsening and the ball dilation on crafted grids.
#include <random>

#include <gtest/gtest.h>

#include "reconplan/proxy/height_map_filters.h"
#include "test_helpers.h"

namespace reconplan::proxy {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

HeightMap grid_from(int w, int h, std::initializer_list<float> rows_top_down) {
  HeightMap m(w, h, 1.0, Vec2d::Zero());
  auto it = rows_top_down.begin();
  for (int j = h - 1; j >= 0; --j)
    for (int i = 0; i < w; ++i) m.at(i, j) = *it++;
  return m;
}

TEST(MedianFilter, RemovesASpikeAndKeepsEdges) {
  HeightMap m(5, 5, 1.0, Vec2d::Zero(), 2.0f);
  m.at(2, 2) = 50.0f;                               // an outlier
  for (int j = 0; j < 5; ++j) m.at(4, j) = 10.0f;   // a wall along the east edge
  const HeightMap f = median_filter_3x3(m);
  EXPECT_FLOAT_EQ(f.at(2, 2), 2.0f);
  EXPECT_FLOAT_EQ(f.at(4, 2), 10.0f);  // window: 3 wall + 3 ground cells, upper median
  EXPECT_FLOAT_EQ(f.at(0, 0), 2.0f);
}

TEST(MedianFilter, IgnoresInvalidCellsAndKeepsThemInvalid) {
  HeightMap m = grid_from(3, 3, {kNaN, 1, kNaN,  //
                                 1, 7, 3,        //
                                 kNaN, 5, kNaN});
  const HeightMap f = median_filter_3x3(m);
  EXPECT_TRUE(std::isnan(f.at(0, 0)));
  EXPECT_TRUE(std::isnan(f.at(2, 2)));
  // Centre: valid values {1, 1, 7, 3, 5} → median 3.
  EXPECT_FLOAT_EQ(f.at(1, 1), 3.0f);
}

TEST(HoleFilling, GivesEachHoleTheMedianOfItsValidNeighbours) {
  HeightMap m = grid_from(3, 3, {1, 2, 3,  //
                                 4, kNaN, 6,  //
                                 7, 8, 9});
  const HoleFillStats s = fill_holes(m);
  EXPECT_EQ(s.filled, 1u);
  EXPECT_EQ(s.remaining, 0u);
  EXPECT_FLOAT_EQ(m.at(1, 1), 6.0f);  // upper median of 1,2,3,4,6,7,8,9
}

TEST(HoleFilling, NeedsMoreThanTwoValidNeighbours) {
  // A lone valid cell: none of its neighbours has more than one valid neighbour.
  HeightMap lone(5, 5, 1.0, Vec2d::Zero());
  lone.at(2, 2) = 4.0f;
  const HoleFillStats s = fill_holes(lone);
  EXPECT_EQ(s.filled, 0u);
  EXPECT_EQ(s.remaining, 24u);

  // Two valid cells: still nothing has three valid neighbours.
  HeightMap two(4, 1, 1.0, Vec2d::Zero());
  two.at(0, 0) = 1.0f;
  two.at(1, 0) = 2.0f;
  EXPECT_EQ(fill_holes(two).filled, 0u);
}

TEST(HoleFilling, FillsALargeHoleFromItsRimInPasses) {
  HeightMap m(9, 9, 1.0, Vec2d::Zero(), 5.0f);
  for (int j = 2; j <= 6; ++j)
    for (int i = 2; i <= 6; ++i) m.at(i, j) = kNaN;
  const HoleFillStats s = fill_holes(m);
  EXPECT_EQ(s.filled, 25u);
  EXPECT_EQ(s.remaining, 0u);
  EXPECT_GE(s.passes, 3u);  // the rim first, the centre last
  for (float z : m.z) EXPECT_FLOAT_EQ(z, 5.0f);
}

TEST(HoleFilling, IsIndependentOfScanOrder) {
  // A pass must read the state before the pass: mirrored input gives mirrored output.
  std::mt19937 rng(3);
  HeightMap m(12, 9, 1.0, Vec2d::Zero());
  for (float& z : m.z) z = (rng() % 3 == 0) ? kNaN : static_cast<float>(rng() % 10);
  HeightMap mirrored = m;
  for (int j = 0; j < m.height; ++j)
    for (int i = 0; i < m.width; ++i) mirrored.at(m.width - 1 - i, j) = m.at(i, j);
  fill_holes(m);
  fill_holes(mirrored);
  for (int j = 0; j < m.height; ++j)
    for (int i = 0; i < m.width; ++i) {
      const float a = m.at(i, j), b = mirrored.at(m.width - 1 - i, j);
      EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << i << "," << j;
    }
}

TEST(BlockMax, KeepsTheMaximumOfEachBlock) {
  HeightMap m(5, 3, 0.5, Vec2d(1, 2), 0.0f);
  m.at(4, 2) = 9.0f;
  m.at(1, 0) = 3.0f;
  const HeightMap c = block_max(m, 2);
  ASSERT_EQ(c.width, 3);
  ASSERT_EQ(c.height, 2);
  EXPECT_DOUBLE_EQ(c.cell_size, 1.0);
  EXPECT_FLOAT_EQ(c.at(0, 0), 3.0f);
  EXPECT_FLOAT_EQ(c.at(2, 1), 9.0f);
  EXPECT_FLOAT_EQ(c.at(1, 1), 0.0f);
}

TEST(BallDilation, NoPointAboveTheDilationIsCloserThanTheRadius) {
  // Random city-like height field; random points at or above the dilated height must keep the
  // radius to the brute-force nearest column.
  std::mt19937 rng(11);
  HeightMap m(24, 20, 0.5, Vec2d(-3, 4), 0.0f);
  for (int b = 0; b < 6; ++b) {
    const int i0 = rng() % 20, j0 = rng() % 16, w = 1 + rng() % 5, h = 1 + rng() % 5;
    const float z = 2.0f + static_cast<float>(rng() % 200) / 10.0f;
    for (int j = j0; j < std::min(m.height, j0 + h); ++j)
      for (int i = i0; i < std::min(m.width, i0 + w); ++i) m.at(i, j) = z;
  }
  const double radius = 2.5;
  const HeightMap d = dilate_ball(m, radius);
  std::uniform_real_distribution<double> ux(m.origin.x(), m.max_x()), uy(m.origin.y(), m.max_y()),
      uz(0.0, 0.5);
  for (int k = 0; k < 3000; ++k) {
    const Vec2d xy(ux(rng), uy(rng));
    const int i = std::clamp(d.column_of(xy.x()), 0, d.width - 1), j = std::clamp(d.row_of(xy.y()), 0, d.height - 1);
    const Vec3d p(xy.x(), xy.y(), d.at(i, j) + uz(rng) * (k % 2));  // on the boundary or a bit above
    ASSERT_GE(testing::distance_to_height_field(m, p), radius - 1e-6) << p.transpose();
  }
}

TEST(BallDilation, AddsExactlyTheRadiusOverFlatGroundAndReachesSideways) {
  HeightMap m(9, 9, 0.5, Vec2d::Zero(), 1.0f);
  m.at(4, 4) = 6.0f;  // a pole
  const HeightMap d = dilate_ball(m, 2.0);
  EXPECT_NEAR(d.at(0, 0), 3.0, 1e-5);       // far from the pole: ground + radius
  EXPECT_NEAR(d.at(4, 4), 8.0, 1e-5);       // on the pole: pole + radius
  EXPECT_NEAR(d.at(5, 4), 8.0, 1e-5);       // a neighbour touches the pole's square
  // Two cells away the gap to the pole's square is one cell (0.5 m): sqrt(4 − 0.25) above it.
  EXPECT_NEAR(d.at(6, 4), 6.0 + std::sqrt(4.0 - 0.25), 1e-5);
}

TEST(MinFilter, IsTheMinimumOverTheWindow) {
  HeightMap m(7, 5, 1.0, Vec2d::Zero(), 10.0f);
  m.at(3, 2) = 1.0f;
  const HeightMap f = min_filter_square(m, 1);
  EXPECT_FLOAT_EQ(f.at(2, 1), 1.0f);
  EXPECT_FLOAT_EQ(f.at(4, 3), 1.0f);
  EXPECT_FLOAT_EQ(f.at(5, 2), 10.0f);
  EXPECT_FLOAT_EQ(f.at(1, 2), 10.0f);
}

}  // namespace
}  // namespace reconplan::proxy
