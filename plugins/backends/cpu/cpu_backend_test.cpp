// cpu backend: visibility against brute-force segment tests, its statistics and its observation
// memory. What every backend promises (incremental state against a rebuild, predicted ΔO against
// the change made, moving-view candidates, argument checks) is the contract suite's
// (tests/backends), which runs this backend.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "reconplan/geometry/triangle_bvh.h"
#include "reconplan/util/error.h"
#include "test_scenes.h"

namespace reconplan::cpu {
namespace {

using testing::Engine;
using testing::make_engine;

constexpr double kDeg = std::numbers::pi / 180.0;

ViewPose pose(double x, double y, double z, double yaw, double pitch) {
  ViewPose p;
  p.position = Vec3d(x, y, z);
  p.yaw_deg = yaw;
  p.pitch_deg = pitch;
  return p;
}

// Visibility written independently of the backend: distance, facing, frustum with margin from
// the camera's fields of view, and a segment test against a plain BVH.
std::vector<std::uint32_t> brute_force_visible(const Engine& e, const ViewPose& v, const EngineOptions& o,
                                               const Camera& camera, double d_max, double epsilon,
                                               std::size_t* near_boundary = nullptr) {
  const TriangleBvh bvh(e.mesh);
  const double tw = std::tan((camera.horizontal_fov_rad() - o.fov_margin_deg * kDeg) / 2);
  const double th = std::tan((camera.vertical_fov_rad() - o.fov_margin_deg * kDeg) / 2);
  const Eigen::Isometry3d cam_from_world = v.cam_from_world();
  std::vector<std::uint32_t> out;
  for (std::uint32_t s = 0; s < e.samples.size(); ++s) {
    const Vec3d p = e.samples.positions[s].cast<double>(), n = e.samples.normals[s].cast<double>();
    const Vec3d to_camera = v.position - p;
    const double d = to_camera.norm();
    const Vec3d q = cam_from_world * p;
    if (near_boundary) {
      const bool edge = std::abs(std::abs(q.x() / q.z()) - tw) < 1e-4 || std::abs(std::abs(q.y() / q.z()) - th) < 1e-4 ||
                        std::abs(d - d_max) < 1e-3;
      *near_boundary += edge;
    }
    if (d > d_max) continue;
    if (n.dot(to_camera) / d <= std::cos(o.max_observation_angle_deg * kDeg)) continue;
    if (!(q.z() > 0 && std::abs(q.x()) <= q.z() * tw && std::abs(q.y()) <= q.z() * th)) continue;
    if (bvh.segment_intersects(v.position, p + to_camera / d * epsilon)) continue;
    out.push_back(s);
  }
  return out;
}

std::size_t mismatches(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  std::vector<std::uint32_t> diff;
  std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(diff));
  return diff.size();
}

TEST(CpuVisibility, MatchesBruteForceOnOccluderBackFacesFrustumAndReach) {
  const EngineOptions options;
  const Camera camera;
  const double d_max = 30.0;
  auto e = make_engine(testing::town(), 4.0, d_max, options, camera);
  const ViewPose poses[] = {
      pose(0, 0, 25, 0, -90),      // nadir over the building: roof visible, walls not, ground shadowed
      pose(-18, 0, 6, 90, -10),    // looking east at the west wall: the building hides the ground behind it
      pose(12, 12, 15, 225, -35),  // oblique towards the building
      pose(0, -15, 28, 0, -90),    // high: d_max cuts the far corners of the footprint
  };
  std::size_t total_visible = 0;
  for (const ViewPose& v : poses) {
    std::size_t boundary = 0;
    const auto expected = brute_force_visible(*e, v, options, camera, d_max, 0.02, &boundary);
    const auto got = e->backend->visible_samples(v);
    EXPECT_LE(mismatches(expected, got), boundary + 2) << "pose at " << v.position.transpose();
    EXPECT_GT(got.size(), 20u);
    total_visible += got.size();
  }
  EXPECT_GT(total_visible, 500u);
}

TEST(CpuVisibility, OccluderHidesTheGroundBehindIt) {
  const Camera camera;
  auto e = make_engine(testing::town(), 4.0, 60.0, {}, camera);
  // Looking east at the building from its west: ground samples right behind it (x in (4, 10))
  // are hidden, while ground samples in front of it (x < -4) are seen.
  const ViewPose v = pose(-19, 0, 3, 90, -5);
  const auto seen = e->backend->visible_samples(v);
  std::size_t behind = 0, front = 0;
  for (std::uint32_t s : seen) {
    const Vec3f& p = e->samples.positions[s];
    if (p.z() > 0.01f) continue;
    if (p.x() > 4.5f && p.x() < 8.0f && std::abs(p.y()) < 1.5f) ++behind;
    if (p.x() < -5.0f && std::abs(p.y()) < 1.5f) ++front;
  }
  EXPECT_EQ(behind, 0u);
  EXPECT_GT(front, 5u);
}

TEST(CpuVisibility, BackFacesAreNeverSeen) {
  // A horizontal plane facing down, seen from above: nothing is visible.
  auto e = make_engine(testing::quad(Vec3f(-5, -5, 0), Vec3f(0, 10, 0), Vec3f(10, 0, 0)), 4.0, 50.0);
  ASSERT_LT(e->samples.normals[0].z(), -0.99f);
  EXPECT_TRUE(e->backend->visible_samples(pose(0, 0, 10, 0, -90)).empty());
  EXPECT_FALSE(e->backend->visible_samples(pose(0, 0, -10, 0, 90)).empty());
}

TEST(CpuVisibility, FovMarginShrinksTheFootprint) {
  Camera camera;
  EngineOptions wide, narrow;
  wide.fov_margin_deg = 0.0;
  narrow.fov_margin_deg = 6.0;
  auto e = make_engine(testing::quad(Vec3f(-30, -30, 0), Vec3f(60, 0, 0), Vec3f(0, 60, 0), 2), 9.0, 100.0, wide, camera);
  const ViewPose v = pose(0, 0, 20, 0, -90);
  const auto all = e->backend->visible_samples(v);
  const auto reduced = testing::make_backend(*e, narrow, camera)->visible_samples(v);
  // Nadir at 20 m, yaw 0: image x is east. Footprint half widths from the reduced angles.
  const double hw = 20 * std::tan((camera.horizontal_fov_rad() - 6 * kDeg) / 2);
  const double hh = 20 * std::tan((camera.vertical_fov_rad() - 6 * kDeg) / 2);
  const double fw = 20 * std::tan(camera.horizontal_fov_rad() / 2), fh = 20 * std::tan(camera.vertical_fov_rad() / 2);
  for (std::uint32_t s : reduced) {
    const Vec3f& p = e->samples.positions[s];
    EXPECT_LE(std::abs(p.x()), hw + 1e-3);
    EXPECT_LE(std::abs(p.y()), hh + 1e-3);
  }
  std::size_t inside_full = 0;
  for (std::uint32_t s = 0; s < e->samples.size(); ++s) {
    const Vec3f& p = e->samples.positions[s];
    inside_full += std::abs(p.x()) < fw - 1e-3 && std::abs(p.y()) < fh - 1e-3;
  }
  EXPECT_NEAR(double(all.size()), double(inside_full), 3.0);
  const double area_ratio = (hw * hh) / (fw * fh);
  EXPECT_NEAR(double(reduced.size()) / all.size(), area_ratio, 0.05);
}

TEST(CpuVisibility, ReachStopsAtDmax) {
  auto e = make_engine(testing::quad(Vec3f(-30, -30, 0), Vec3f(60, 0, 0), Vec3f(0, 60, 0), 2), 4.0, 21.0);
  const ViewPose v = pose(0, 0, 20, 0, -90);
  for (std::uint32_t s : e->backend->visible_samples(v)) {
    EXPECT_LE((e->samples.positions[s].cast<double>() - v.position).norm(), 21.0 + 1e-4);
  }
  // Footprint corners are ~22 m away: without the reach limit more samples would be seen.
  auto far = make_engine(testing::quad(Vec3f(-30, -30, 0), Vec3f(60, 0, 0), Vec3f(0, 60, 0), 2), 4.0, 60.0);
  EXPECT_GT(far->backend->visible_samples(v).size(), e->backend->visible_samples(v).size());
}

TEST(CpuVisibility, SingleRaysAndStreamsAgree) {
  const Camera camera;
  auto e = make_engine(testing::town(), 4.0, 40.0, {}, camera);
  auto single = testing::make_backend(*e, {}, camera, "single");
  for (const ViewPose& v : {pose(-18, 0, 6, 90, -10), pose(10, -10, 20, 315, -50)}) {
    EXPECT_EQ(single->visible_samples(v), e->backend->visible_samples(v));
  }
}

TEST(CpuBackend, ClosestHitsOnTheProxy) {
  auto e = make_engine(testing::town(), 1.0, 40.0);
  const Ray rays[] = {{Vec3f(0, 0, 30), Vec3f(0, 0, -1)}, {Vec3f(15, 15, 30), Vec3f(0, 0, -2)},
                      {Vec3f(0, 0, 30), Vec3f(0, 0, 1)}};
  Hit hits[3];
  e->backend->intersect(rays, hits);
  EXPECT_NEAR(hits[0].t, 20.0f, 1e-4);  // roof at z = 10
  EXPECT_NEAR(hits[1].t, 15.0f, 1e-4);  // ground, direction of length 2
  EXPECT_FALSE(hits[2].hit());
}

// Random sequences of add / remove / move: the incremental state equals a full rebuild, and the
// predicted ΔO of candidates and removals equals the change actually made.
TEST(CpuBackend, StatisticsCountCandidatesAndRays) {
  auto e = make_engine(testing::town(), 2.0, 35.0);
  Backend& b = *e->backend;
  b.set_views(std::vector<ViewPose>{pose(0, 0, 25, 0, -90), pose(-10, 0, 20, 90, -45)});
  std::vector<CandidateQuery> queries(5);
  for (int i = 0; i < 5; ++i) queries[i].position = Vec3d(-15 + 7 * i, 5, 18);
  std::vector<CandidateResult> results(queries.size());
  b.evaluate_candidates(queries, results);
  b.evaluate_candidates(queries, results);
  const auto stats = b.statistics();
  EXPECT_EQ(stats["candidates_evaluated"].get<std::uint64_t>(), 10u);
  EXPECT_GT(stats["rays_cast"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(stats["activations"].get<std::uint64_t>(), 0u);  // set_views rebuilds, it activates nothing
}

TEST(CpuBackend, ObservationMemoryStaysWithinSixteenBytesPerRay) {
  // 36 nadir views 4 m apart: each sample is seen by about 16 of them.
  auto e = make_engine(testing::town(), 4.0, 40.0);
  std::vector<ViewPose> views;
  for (int i = 0; i < 36; ++i) views.push_back(pose(-10 + 4 * (i % 6), -10 + 4 * (i / 6), 25, 0, -90));
  e->backend->set_views(views);
  const EngineFigures f = e->backend->figures();
  ASSERT_GT(f.num_observation_rays, 1000u);
  const double per_ray = double(f.observation_bytes) / f.num_observation_rays;
  // One spare slot per non-empty list, nothing else.
  auto spare_bound = [&] {
    std::size_t lists = 0, rays = 0;
    for (std::uint32_t n : e->backend->observation_counts()) lists += n > 0, rays += n;
    return double(sizeof(ObservationRay)) * (1.0 + double(lists) / rays);
  };
  EXPECT_GE(per_ray, double(sizeof(ObservationRay)));
  EXPECT_LE(per_ray, spare_bound() * 1.001);
  EXPECT_LE(per_ray, 16.0);  // the engine's memory target (issue 3)
  // Moving views around keeps the slack small (holes are compacted away).
  for (std::uint32_t id = 0; id < 36; ++id) {
    e->backend->deactivate_views({&id, 1});
    ViewPose moved = views[id];
    moved.position += Vec3d(3, -2, 1);
    e->backend->activate_views({&id, 1}, {&moved, 1});
  }
  const EngineFigures g = e->backend->figures();
  EXPECT_LT(double(g.observation_bytes) / g.num_observation_rays, spare_bound() * 1.06);
  EXPECT_LE(double(g.observation_bytes) / g.num_observation_rays, 16.0);
}

}  // namespace
}  // namespace reconplan::cpu
