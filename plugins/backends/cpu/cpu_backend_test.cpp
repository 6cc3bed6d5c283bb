// cpu backend: visibility against brute-force segment tests, incremental state against full
// recomputation, and the ΔO the backend predicts against the change it then makes.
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
TEST(CpuBackend, IncrementalStateEqualsFullRecomputation) {
  const Camera camera;
  EngineOptions options;
  auto e = make_engine(testing::town(), 3.0, 35.0, options, camera);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(-18, 18), z(12, 30), yaw(0, 360), pitch(-90, -30);
  auto random_pose = [&] { return pose(xy(rng), xy(rng), z(rng), yaw(rng), pitch(rng)); };
  std::vector<ViewPose> initial;
  for (int i = 0; i < 6; ++i) initial.push_back(random_pose());
  Backend& b = *e->backend;
  b.set_views(initial);
  ASSERT_NEAR(b.objective(), b.figures().objective, 1e-6 * b.objective());

  auto check_against_rebuild = [&] {
    std::vector<ViewPose> active;
    for (std::uint32_t id = 0; id < b.num_views(); ++id) {
      if (b.is_active(id)) active.push_back(b.view(id));
    }
    auto fresh = testing::make_backend(*e, options, camera);
    fresh->set_views(active);
    EXPECT_NEAR(b.objective(), fresh->objective(), 1e-4 * std::max(1.0, fresh->objective()));
    EXPECT_NEAR(b.objective(), b.figures().objective, 1e-5 * std::max(1.0, b.objective()));
    EXPECT_EQ(b.observation_counts(), fresh->observation_counts());
    const auto h = b.sample_values(), hf = fresh->sample_values();
    for (std::size_t s = 0; s < h.size(); ++s) ASSERT_NEAR(h[s], hf[s], 1e-4) << "sample " << s;
    EXPECT_EQ(b.figures().num_unseen, fresh->figures().num_unseen);
  };

  int moves = 0, removals = 0, additions = 0;
  for (int step = 0; step < 24; ++step) {
    const int op = static_cast<int>(rng() % 3);
    std::vector<std::uint32_t> active, inactive;
    for (std::uint32_t id = 0; id < b.num_views(); ++id) (b.is_active(id) ? active : inactive).push_back(id);
    if (op == 0 || active.empty()) {  // add
      const ViewPose p = random_pose();
      CandidateQuery q{p.position, false, p.yaw_deg, p.pitch_deg};
      CandidateResult r;
      b.evaluate_candidates({&q, 1}, {&r, 1});
      const double before = b.objective();
      b.add_view(p);
      EXPECT_NEAR(b.objective() - before, r.delta_objective, 1e-3 * std::max(1.0, std::abs(r.delta_objective)));
      ++additions;
    } else if (op == 1 || inactive.empty()) {  // remove
      const std::uint32_t id = active[rng() % active.size()];
      const double predicted = b.removal_delta(id), before = b.objective();
      const std::uint32_t ids[] = {id};
      b.deactivate_views(ids);
      EXPECT_NEAR(b.objective() - before, predicted, 1e-3 * std::max(1.0, std::abs(predicted)));
      ++removals;
    } else {  // move an inactive view to a searched orientation
      const std::uint32_t id = inactive[rng() % inactive.size()];
      CandidateQuery q;
      q.position = random_pose().position;
      CandidateResult r;
      b.evaluate_candidates({&q, 1}, {&r, 1});
      EXPECT_GE(r.pose.pitch_deg, options.min_pitch_deg);
      EXPECT_LE(r.pose.pitch_deg, options.max_pitch_deg);
      const double before = b.objective();
      const std::uint32_t ids[] = {id};
      b.activate_views(ids, {&r.pose, 1});
      EXPECT_NEAR(b.objective() - before, r.delta_objective, 1e-3 * std::max(1.0, std::abs(r.delta_objective)));
      ++moves;
    }
    if (step % 6 == 5) check_against_rebuild();
  }
  EXPECT_GT(moves + removals + additions, 20);
  check_against_rebuild();
}

TEST(CpuBackend, CandidatesAreIndependentAndBatchedLikeSingle) {
  auto e = make_engine(testing::town(), 2.0, 35.0);
  Backend& b = *e->backend;
  b.set_views(std::vector<ViewPose>{pose(0, 0, 25, 0, -90), pose(-10, 0, 20, 90, -45)});
  std::vector<CandidateQuery> queries;
  for (int i = 0; i < 5; ++i) {
    CandidateQuery q;
    q.position = Vec3d(-15 + 7 * i, 5, 18);
    queries.push_back(q);
  }
  std::vector<CandidateResult> batch(queries.size());
  const double before = b.objective();
  b.evaluate_candidates(queries, batch);
  EXPECT_EQ(b.objective(), before);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    CandidateResult one;
    b.evaluate_candidates({&queries[i], 1}, {&one, 1});
    EXPECT_EQ(one.delta_objective, batch[i].delta_objective);
    EXPECT_EQ(one.pose.yaw_deg, batch[i].pose.yaw_deg);
    EXPECT_LE(batch[i].delta_objective, 0.0);
  }
  const auto stats = b.statistics();
  EXPECT_GE(stats["candidates_evaluated"].get<std::uint64_t>(), 10u);
  EXPECT_GT(stats["rays_cast"].get<std::uint64_t>(), 0u);
}

// A candidate naming a moving view is judged in place exactly as after deactivating that view,
// and the state stays untouched.
TEST(CpuBackend, MovingViewCandidatesEqualDeactivatingTheViewFirst) {
  auto e = make_engine(testing::town(), 2.0, 35.0);
  Backend& b = *e->backend;
  std::vector<ViewPose> views;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) views.push_back(pose(-12 + 12 * i, -12 + 12 * j, 24, 30.0 * (i + j), -70));
  b.set_views(views);
  const std::uint32_t moving = 4;  // the centre view: its samples are seen by its neighbours too
  std::vector<CandidateQuery> queries;
  for (int k = 0; k < 6; ++k) {
    CandidateQuery q;
    q.position = views[moving].position + Vec3d(3.0 * (k % 3) - 3.0, 2.0 * (k / 3), 1.5 * k - 2.0);
    q.search_orientation = k % 2 == 0;
    q.yaw_deg = 40.0 * k;
    q.pitch_deg = -60.0;
    q.moving_view = moving;
    queries.push_back(q);
  }
  queries[5].position = views[moving].position;  // staying put: ΔO of the view's own pose
  queries[5].yaw_deg = views[moving].yaw_deg;
  queries[5].pitch_deg = views[moving].pitch_deg;
  const double before = b.objective();
  std::vector<CandidateResult> in_place(queries.size()), after(queries.size());
  b.evaluate_candidates(queries, in_place);
  EXPECT_EQ(b.objective(), before);
  EXPECT_TRUE(b.is_active(moving));

  const std::uint32_t ids[] = {moving};
  const double removal = b.removal_delta(moving);
  b.deactivate_views(ids);
  EXPECT_NEAR(b.objective() - before, removal, 1e-6 * before);
  std::vector<CandidateQuery> plain = queries;
  for (CandidateQuery& q : plain) q.moving_view = kNoView;
  b.evaluate_candidates(plain, after);
  for (std::size_t k = 0; k < queries.size(); ++k) {
    EXPECT_EQ(in_place[k].delta_objective, after[k].delta_objective) << "candidate " << k;
    EXPECT_EQ(in_place[k].pose.yaw_deg, after[k].pose.yaw_deg) << "candidate " << k;
    EXPECT_EQ(in_place[k].pose.pitch_deg, after[k].pose.pitch_deg) << "candidate " << k;
  }
  // Staying put undoes the removal: its ΔO is minus the removal's.
  EXPECT_NEAR(in_place[5].delta_objective, -removal, 1e-6 * before);
  EXPECT_LT(in_place[5].delta_objective, 0.0);

  // A moving view that is not active is a caller error.
  std::vector<CandidateResult> one(1);
  EXPECT_THROW(b.evaluate_candidates({&queries[0], 1}, one), Error);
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

TEST(CpuBackend, BadCallsGiveClearErrors) {
  auto e = make_engine(testing::town(), 1.0, 40.0);
  Backend& b = *e->backend;
  b.set_views(std::vector<ViewPose>{pose(0, 0, 25, 0, -90)});
  const std::uint32_t missing[] = {5}, first[] = {0};
  EXPECT_THROW(b.deactivate_views(missing), Error);
  EXPECT_THROW(b.activate_views(first, std::vector<ViewPose>{pose(0, 0, 20, 0, -90)}), Error);  // already active
  const std::uint32_t twice[] = {0, 0};
  try {
    b.deactivate_views(twice);
    ADD_FAILURE() << "a view named twice was accepted";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("view 0 is named twice"), std::string::npos) << err.what();
  }
  EXPECT_TRUE(b.is_active(0));  // a rejected call changes nothing
  EXPECT_THROW(b.move_views(first, std::vector<ViewPose>{}), Error);  // no pose for the view
  CandidateQuery q;
  q.position = Vec3d(std::nan(""), 0, 0);
  CandidateResult r;
  EXPECT_THROW(b.evaluate_candidates({&q, 1}, {&r, 1}), Error);
  EngineOptions bad;
  bad.fov_margin_deg = 200;
  EXPECT_THROW(testing::make_backend(*e, bad, Camera{}), ConfigError);
}

}  // namespace
}  // namespace reconplan::cpu
