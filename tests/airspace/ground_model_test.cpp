// The ground below the drone (issue 16): the opening keeps terrain and removes buildings; the
// min-distance airspace measures floor and ceiling from it, and its clearance stays a lower bound
// on steep ground.
#include "reconplan/airspace/ground_model.h"

#include <random>

#include <gtest/gtest.h>

#include "height_field_mesh.h"
#include "reconplan/airspace/min_distance_airspace.h"

namespace reconplan {
namespace {

GroundGrid grid(int n, double spacing, const std::function<double(double, double)>& f) {
  GroundGrid g;
  g.nx = g.ny = n;
  g.spacing = spacing;
  g.heights.resize(static_cast<std::size_t>(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) g.at(i, j) = static_cast<float>(f(i * spacing, j * spacing));
  return g;
}

TEST(GroundModel, OpeningKeepsASlopeAndRemovesABuilding) {
  // A 30 % slope with a 20 × 20 m, 15 m high block on it.
  const auto terrain = [](double x, double) { return 0.3 * x; };
  const GroundGrid surface = grid(101, 2.0, [&](double x, double y) {
    const bool block = x >= 80 && x < 100 && y >= 80 && y < 100;
    return terrain(x, y) + (block ? 15.0 : 0.0);
  });
  const GroundGrid ground = ground_by_opening(surface, 25.0);
  for (int j = 0; j < ground.ny; ++j)
    for (int i = 0; i < ground.nx; ++i) {
      EXPECT_LE(ground.at(i, j), surface.at(i, j) + 1e-4f);
      EXPECT_NEAR(ground.at(i, j), terrain(i * 2.0, j * 2.0), 1e-3) << i << "," << j;
    }
  // The plain minimum would have dropped the slope by 0.3 × 25 m.
  const std::vector<float> eroded = square_filter(surface.heights, surface.nx, surface.ny, 13, true);
  EXPECT_LT(eroded[50 * 101 + 50], terrain(100, 100) - 7.0);
}

TEST(GroundModel, SquareFilterMatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.f, 10.f);
  const int nx = 17, ny = 11;
  std::vector<float> v(nx * ny);
  for (float& x : v) x = u(rng);
  for (int r : {1, 3, 20})
    for (bool minimum : {true, false}) {
      const std::vector<float> out = square_filter(v, nx, ny, r, minimum);
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          float best = minimum ? 1e9f : -1e9f;
          for (int b = std::max(0, j - r); b <= std::min(ny - 1, j + r); ++b)
            for (int a = std::max(0, i - r); a <= std::min(nx - 1, i + r); ++a)
              best = minimum ? std::min(best, v[b * nx + a]) : std::max(best, v[b * nx + a]);
          ASSERT_EQ(out[j * nx + i], best) << r << minimum << i << j;
        }
    }
}

/// A terrace: a 150 m wide pit at z = 0 next to a plateau at z = 118 (a vertical wall between),
/// meshed as one height field of 10 m cells.
TriangleMesh terrace_mesh() {
  return test::height_field_mesh(31, 31, 10.f, [](float x, float) { return x >= 150.f ? 118.f : 0.f; });
}

TEST(MinDistanceAirspace, FloorAndCeilingFollowTheGroundBelow) {
  MinDistanceAirspaceOptions o;  // floor 2.5, ceiling 120
  const MinDistanceAirspace a(terrace_mesh(), o);
  EXPECT_NEAR(a.ground_height(Vec2d(50, 150)), 0.0, 1e-3);
  EXPECT_NEAR(a.ground_height(Vec2d(250, 150)), 118.0, 1e-3);
  // Over the plateau a drone may fly up to 118 + 120 m, not 120 m above the pit.
  EXPECT_TRUE(a.is_safe(Vec3d(250, 150, 118 + 100)));
  EXPECT_FALSE(a.is_safe(Vec3d(250, 150, 118 + 121)));
  EXPECT_TRUE(a.is_safe(Vec3d(50, 150, 100)));
  EXPECT_FALSE(a.is_safe(Vec3d(50, 150, 121)));
  EXPECT_NEAR(a.bounds().max().z(), 238.0, 1e-3);
}

TEST(MinDistanceAirspace, ClearanceIsALowerBoundOnSteepGround) {
  const MinDistanceAirspace a(terrace_mesh(), MinDistanceAirspaceOptions{});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-5, 305), uz(-5, 245), unit(-1, 1);
  int checked = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec3d p(ux(rng), ux(rng), uz(rng));
    const double c = a.clearance(p);
    if (c <= 0.05) continue;
    ++checked;
    for (int s = 0; s < 20; ++s) {  // points inside the ball of radius c stay safe
      Vec3d d(unit(rng), unit(rng), unit(rng));
      if (d.norm() < 1e-6) continue;
      const Vec3d q = p + 0.999 * c * d.normalized();
      ASSERT_TRUE(a.is_safe(q)) << "clearance " << c << " at (" << p.transpose() << ") but (" << q.transpose()
                                << ") is unsafe";
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(MinDistanceAirspace, AGivenGroundIsUsed) {
  MinDistanceAirspaceOptions o;
  GroundGrid g = grid(11, 10.0, [](double x, double) { return 0.5 * x; });
  const MinDistanceAirspace a(terrace_mesh(), o, g);
  EXPECT_NEAR(a.ground_height(Vec2d(40, 20)), 20.0, 1e-4);
  EXPECT_EQ(a.ground().nx, 11);
}

}  // namespace
}  // namespace reconplan
