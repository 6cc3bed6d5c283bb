// Backend-independent engine pieces: summary figures, the sample grid's range query, the frustum
// test, the stored observation rays and the orientation search on synthetic gains.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "reconplan/engine/backend.h"
#include "reconplan/engine/frustum.h"
#include "reconplan/engine/observation.h"
#include "reconplan/engine/orientation_search.h"
#include "reconplan/engine/sample_grid.h"

namespace reconplan {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(EngineFigures, ComputedFromValuesAndCounts) {
  const std::vector<float> h = {0.0f, 0.0f, 1.0f, 2.0f, 3.0f, 4.0f};
  const std::vector<std::uint32_t> n = {0, 1, 2, 3, 4, 5};
  const EngineFigures f = compute_figures(h, n, ObjectiveParams{3.0f, 2.0f});
  EXPECT_EQ(f.num_samples, 6u);
  EXPECT_EQ(f.num_unseen, 1u);
  // λ + 9 for the unseen sample, 9 for h = 0 seen once, 4, 1, 0, 0.
  EXPECT_DOUBLE_EQ(f.objective, 11 + 9 + 4 + 1);
  EXPECT_NEAR(f.fraction_h_ge_hmax, 2.0 / 6, 1e-12);
  EXPECT_NEAR(f.fraction_h_ge_1, 4.0 / 6, 1e-12);
  EXPECT_NEAR(f.mean_h, 10.0 / 6, 1e-12);
  EXPECT_NEAR(f.h_quantiles[2], 1.5, 1e-12);  // median of 0 0 1 2 3 4
  EXPECT_NEAR(f.h_quantiles[4], 3.75, 1e-12);
  const auto j = to_json(f);
  EXPECT_EQ(j["num_unseen"], 1);
  EXPECT_THROW(compute_figures(h, std::vector<std::uint32_t>{1}, {}), Error);
}

TEST(ObservationRay, StoresTheLocalDirectionWithinItsDocumentedError) {
  // Random normals and cameras on the facing side, observation angles up to 89°: the stored
  // direction (16-bit x and y, z recomputed) is within 2.2e-5 rad / cos θ of the exact one.
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst_ratio = 0.0;
  for (int i = 0; i < 20000; ++i) {
    Vec3d n(g(rng), g(rng), g(rng));
    n.normalize();
    Vec3d t = n.unitOrthogonal(), b = n.cross(t);
    const double theta = std::acos(std::cos(89.0 * kDeg) + u(rng) * (1.0 - std::cos(89.0 * kDeg)));
    const double phi = 2.0 * std::numbers::pi * u(rng);
    const Vec3d dir = std::cos(theta) * n + std::sin(theta) * (std::cos(phi) * t + std::sin(phi) * b);
    const double distance = 1.0 + 60.0 * u(rng);
    const Vec3d p(g(rng) * 50, g(rng) * 50, g(rng) * 10);
    const Vec3d c = p + distance * dir;
    const float pf[3] = {float(p.x()), float(p.y()), float(p.z())}, nf[3] = {float(n.x()), float(n.y()), float(n.z())},
                cf[3] = {float(c.x()), float(c.y()), float(c.z())};
    const ObservationRay r = make_observation_ray(pf, nf, cf, 7);
    EXPECT_EQ(r.view, 7u);
    EXPECT_NEAR(r.distance_m, distance, 1e-4 * distance);
    EXPECT_NEAR(r.dir_z(), std::cos(theta), 2.2e-5 / std::cos(theta) + 1e-6);
    // The angle of the stored local direction to the normal (local z).
    const Vec3d local(r.dir_x(), r.dir_y(), r.dir_z());
    EXPECT_NEAR(local.norm(), 1.0, 1e-4);
    const double error = std::abs(std::acos(std::clamp(local.z() / local.norm(), -1.0, 1.0)) - theta);
    worst_ratio = std::max(worst_ratio, error * std::cos(theta));
  }
  EXPECT_LT(worst_ratio, 2.2e-5);
  EXPECT_GT(worst_ratio, 1e-7);  // the stored values are quantized: the check measures something
}

TEST(SampleGrid, BallQueryFindsExactlyTheSamplesInRange) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-50, 50);
  std::vector<Vec3f> p(3000);
  for (auto& x : p) x = Vec3f(u(rng), u(rng), 0.2f * u(rng));
  const SampleGrid grid(p, 7.0f);
  // The sorted order is a permutation and each cell a contiguous range.
  std::vector<std::uint32_t> ids = grid.sorted_ids();
  std::sort(ids.begin(), ids.end());
  for (std::uint32_t i = 0; i < ids.size(); ++i) ASSERT_EQ(ids[i], i);
  for (const Vec3f& c : {Vec3f(0, 0, 0), Vec3f(45, -40, 5), Vec3f(-70, 0, 0)}) {
    std::vector<std::uint32_t> cells;
    grid.cells_in_ball(c, 20.0f, cells);
    std::size_t found = 0, expected = 0;
    for (std::uint32_t cell : cells) {
      for (std::uint32_t k = grid.cell_begin(cell); k < grid.cell_end(cell); ++k) {
        found += (p[grid.sorted_ids()[k]] - c).norm() <= 20.0f;
      }
    }
    for (const auto& x : p) expected += (x - c).norm() <= 20.0f;
    EXPECT_EQ(found, expected);
  }
}

TEST(Frustum, MarginShrinksBothAngles) {
  const Camera camera;
  const FrustumShape full = frustum_shape(camera, 0.0), reduced = frustum_shape(camera, 2.0);
  EXPECT_NEAR(std::atan(full.tan_half_width) * 2, camera.horizontal_fov_rad(), 1e-6);
  EXPECT_NEAR(std::atan(reduced.tan_half_width) * 2, camera.horizontal_fov_rad() - 2 * kDeg, 1e-6);
  EXPECT_NEAR(std::atan(reduced.tan_half_height) * 2, camera.vertical_fov_rad() - 2 * kDeg, 1e-6);
  // A direction 0.5° inside the full half width is outside the reduced frustum.
  const float x = std::tan(camera.horizontal_fov_rad() / 2 - 0.5 * kDeg);
  EXPECT_TRUE(in_frustum(x, 0, 1, full));
  EXPECT_FALSE(in_frustum(x, 0, 1, reduced));
  EXPECT_FALSE(in_frustum(0, 0, -1, full));
  EXPECT_THROW(frustum_shape(camera, 60.0), ConfigError);
}

// Gains clustered around one direction: the search looks there.
TEST(OrientationSearch, FindsTheDirectionOfTheGains) {
  OrientationSearchSettings s;
  s.frustum = frustum_shape(Camera{}, 1.0);
  const OrientationSearch search(s);
  std::mt19937 rng(9);
  std::normal_distribution<float> jitter(0.0f, 0.04f);
  for (const auto& [yaw, pitch] : {std::pair{120.0, -35.0}, {0.0, -90.0}, {300.0, -5.0}}) {
    ViewPose target;
    target.yaw_deg = yaw;
    target.pitch_deg = pitch;
    const Vec3d axis = target.forward();
    std::vector<float> x, y, z, g;
    for (int i = 0; i < 4000; ++i) {
      Vec3d d = (axis + Vec3d(jitter(rng), jitter(rng), jitter(rng))).normalized();
      if (i % 4 == 0) d = Vec3d(jitter(rng), jitter(rng), -1.0 + std::abs(jitter(rng))).normalized() * -1.0;  // noise upwards
      x.push_back(d.x()), y.push_back(d.y()), z.push_back(d.z()), g.push_back(1.0f);
    }
    const OrientationChoice c = search.search({x, y, z, g});
    // Many orientations contain the whole cluster: the choice must collect as much as looking
    // straight at it, and contain the cluster's axis.
    const OrientationChoice at_target = search.evaluate(yaw, pitch, {x, y, z, g});
    EXPECT_GE(c.gain, at_target.gain - 1e-9) << "target yaw " << yaw << " pitch " << pitch;
    ViewPose found;
    found.yaw_deg = c.yaw_deg;
    found.pitch_deg = c.pitch_deg;
    Vec3d in_camera = found.cam_from_world().linear() * axis;
    EXPECT_TRUE(in_frustum(in_camera.x(), in_camera.y(), in_camera.z(), s.frustum))
        << "target yaw " << yaw << " pitch " << pitch << ", found " << c.yaw_deg << " / " << c.pitch_deg;
    EXPECT_GE(c.pitch_deg, s.min_pitch_deg);
    EXPECT_LE(c.pitch_deg, s.max_pitch_deg);
    // The reported gain is the exact sum inside the chosen frustum.
    const OrientationChoice again = search.evaluate(c.yaw_deg, c.pitch_deg, {x, y, z, g});
    EXPECT_EQ(again.gain, c.gain);
    EXPECT_GT(c.count, 2000u);
  }
  // No samples: a valid orientation with zero gain.
  const OrientationChoice none = search.search({});
  EXPECT_EQ(none.gain, 0.0);
}

}  // namespace
}  // namespace reconplan
