// The histogram orientation search against a brute-force search over every orientation of the
// grid (at about the histogram's resolution) on a small scene.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "test_scenes.h"

namespace reconplan::cpu {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(CpuOrientation, HistogramSearchAgreesWithBruteForce) {
  const Camera camera;
  EngineOptions options;
  options.orientation_resolution_deg = 5.0;
  auto e = testing::make_engine(testing::town(), 2.0, 45.0, options, camera);
  Backend& b = *e->backend;
  ViewPose existing;
  existing.position = Vec3d(0, 0, 30);
  b.set_views(std::vector<ViewPose>{existing});
  const OrientationGrid grid = make_orientation_grid(options.min_pitch_deg, options.max_pitch_deg, 5.0);
  const Icosphere sphere(options.histogram_subdivisions);
  for (const Vec3d& position : {Vec3d(-16, -3, 8), Vec3d(12, 14, 18), Vec3d(0, -14, 25)}) {
    std::vector<CandidateQuery> all;
    for (int j = 0; j < grid.num_pitch; ++j) {
      for (int i = 0; i < grid.num_yaw; ++i) all.push_back({position, false, grid.yaw_deg(i), grid.pitch_deg(j)});
    }
    std::vector<CandidateResult> brute(all.size());
    b.evaluate_candidates(all, brute);
    const auto best = std::min_element(brute.begin(), brute.end(),
                                       [](const auto& x, const auto& y) { return x.delta_objective < y.delta_objective; });
    CandidateQuery q;
    q.position = position;
    CandidateResult found;
    b.evaluate_candidates({&q, 1}, {&found, 1});
    ASSERT_LT(best->delta_objective, 0.0);
    // The searched orientation is on the grid, so it can be at best as good as the brute force.
    EXPECT_GE(found.delta_objective, best->delta_objective - 1e-6);
    // ... and it is within a few per cent of it, or at most one bin away from the optimum.
    const double angle = std::acos(std::clamp(found.pose.forward().dot(best->pose.forward()), -1.0, 1.0));
    EXPECT_TRUE(found.delta_objective <= 0.97 * best->delta_objective || angle <= 2 * sphere.max_bin_radius_rad())
        << "found " << found.delta_objective << " at yaw " << found.pose.yaw_deg << " pitch " << found.pose.pitch_deg
        << ", best " << best->delta_objective << " at yaw " << best->pose.yaw_deg << " pitch " << best->pose.pitch_deg;
    EXPECT_LE(found.delta_objective, 0.9 * best->delta_objective);
  }
}

TEST(CpuOrientation, IcosphereBinsAreNearestVertices) {
  const Icosphere sphere(3);
  ASSERT_EQ(sphere.size(), 642u);
  EXPECT_LT(sphere.max_bin_radius_rad(), 6.0 * kDeg);
  std::uint32_t seed = 3;
  int approximate = 0;
  for (int k = 0; k < 2000; ++k) {
    seed = seed * 1664525u + 1013904223u;
    const double u = (seed >> 8) / double(1 << 24);
    seed = seed * 1664525u + 1013904223u;
    const double w = (seed >> 8) / double(1 << 24);
    const double z = 2 * u - 1, a = 2 * std::numbers::pi * w, r = std::sqrt(1 - z * z);
    const Vec3f d = Vec3d(r * std::cos(a), r * std::sin(a), z).cast<float>();
    std::uint32_t brute = 0;
    for (std::uint32_t v = 1; v < sphere.size(); ++v) {
      if (sphere.vertices()[v].dot(d) > sphere.vertices()[brute].dot(d)) brute = v;
    }
    const std::uint32_t got = sphere.nearest(d.x(), d.y(), d.z());
    EXPECT_NEAR(sphere.vertices()[got].dot(d), sphere.vertices()[brute].dot(d), 1e-6);
    // The fast histogram binning is the nearest vertex or, near a bin boundary, a neighbour of it.
    const std::uint32_t fast = sphere.bin(d.x(), d.y(), d.z());
    if (fast != got) {
      const auto& nb = sphere.neighbours(got);
      EXPECT_NE(std::find(nb.begin(), nb.end(), fast), nb.end());
      ++approximate;
    }
  }
  EXPECT_LT(approximate, 200);
  // The nadir is a bin centre.
  EXPECT_NEAR(sphere.vertices()[sphere.nearest(0, 0, -1)].z(), -1.0f, 1e-6);
}

TEST(CpuOrientation, GridCoversTheGimbalRange) {
  const OrientationGrid g = make_orientation_grid(-90, 0, 2.5);
  EXPECT_EQ(g.num_yaw, 144);
  EXPECT_EQ(g.num_pitch, 37);
  EXPECT_DOUBLE_EQ(g.pitch_deg(g.num_pitch - 1), 0.0);
  const OrientationGrid odd = make_orientation_grid(-80, 0, 3.0);
  EXPECT_LE(odd.pitch_step_deg, 3.0);
  EXPECT_LE(odd.yaw_step_deg, 3.0);
  EXPECT_NEAR(odd.pitch_deg(odd.num_pitch - 1), 0.0, 1e-9);
  EXPECT_THROW(make_orientation_grid(0, -10, 2.5), ConfigError);
}

}  // namespace
}  // namespace reconplan::cpu
