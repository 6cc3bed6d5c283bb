// The backend contract: what every backend promises through the Backend interface, checked on each
// backend plugin the registry finds and on the analytic test double (tests/optimize). A backend is
// compared only with itself here (its predictions against the changes it makes, its incremental
// state against a rebuild, in-place moves against deactivating first); agreement between backends
// is the cuda backend's parity tests'. A backend that cannot run here (cuda without a device)
// skips with the reason.
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/test_meshes.h"
#include "optimize/analytic_backend.h"
#include "reconplan/engine/backend.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/geometry/samples.h"
#include "reconplan/plugin/plugin_registry.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

constexpr const char* kAnalytic = "analytic";

/// Ground [0, 40]² with an 8 × 8 × 10 m building in the middle, sampled at 2 per m², and smith2018
/// with d_max 35 m.
struct Town {
  TriangleMesh mesh;
  SampleSet samples;
  PluginRegistry registry;
  std::shared_ptr<Heuristic> heuristic;
  EngineScene scene;

  Town() {
    mesh = test::make_plane(40.0f, 8);
    append_mesh(mesh, test::make_box(Vec3f(16, 16, 0), Vec3f(24, 24, 10)));
    samples = sample_surface(mesh, 2.0, 7);
    registry = PluginRegistry::discover();
    const PluginInfo* h = registry.find(PluginKind::Heuristic, "smith2018");
    if (!h) throw Error("the backend contract tests need the smith2018 plugin built next to them");
    ParameterSet hp = default_parameters(h->schema, "heuristic 'smith2018'");
    hp.set("max_distance_m", 35.0, SourceLocation{"test", 1, 1}, true);
    heuristic = registry.create<Heuristic>("smith2018", hp);
    heuristic->setup(scene.camera);
    scene.proxy = &mesh;
    scene.samples = &samples;
    scene.heuristic = heuristic;
  }
};

Town& town() {
  static Town t;
  return t;
}

/// Every backend plugin found, and the analytic double.
std::vector<std::string> backend_names() {
  std::vector<std::string> names = PluginRegistry::discover().names(PluginKind::Backend);
  names.push_back(kAnalytic);
  return names;
}

ViewPose pose(double x, double y, double z, double yaw, double pitch) {
  ViewPose p;
  p.position = Vec3d(x, y, z);
  p.yaw_deg = yaw;
  p.pitch_deg = pitch;
  return p;
}

/// A 3 × 3 network over the town, looking down and inwards.
std::vector<ViewPose> network() {
  std::vector<ViewPose> v;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v.push_back(pose(8 + 12 * i, 8 + 12 * j, 24, 30.0 * (i + j), -70));
  return v;
}

double scale_of(double v) { return std::max(1.0, std::abs(v)); }

class BackendContract : public ::testing::TestWithParam<std::string> {
 protected:
  /// A new backend of the parameter's kind, not set up; skips the test if it cannot run here.
  std::shared_ptr<Backend> make() {
    if (GetParam() == kAnalytic) return std::make_shared<test::AnalyticBackend>();
    Town& t = town();
    const PluginInfo* info = t.registry.find(PluginKind::Backend, GetParam());
    try {
      return t.registry.create<Backend>(GetParam(), default_parameters(info->schema, "backend '" + GetParam() + "'"));
    } catch (const DeviceError& e) {
      skip_reason_ = e.what();
      return nullptr;
    }
  }
  /// A backend set up on the town (nullptr and skip_reason_ set if it cannot run here).
  std::shared_ptr<Backend> make_set_up(const EngineOptions& options = {}) {
    auto b = make();
    if (!b) return b;
    EngineScene scene = town().scene;
    scene.options = options;
    b->setup(scene);
    return b;
  }
  std::string skip_reason_;
};

#define MAKE_OR_SKIP(var, expr)                                             \
  auto var = (expr);                                                        \
  if (!var) GTEST_SKIP() << GetParam() << " cannot run here: " << skip_reason_

TEST_P(BackendContract, CallsBeforeSetupAreCallerErrors) {
  MAKE_OR_SKIP(b, make());
  EXPECT_EQ(b->specs().name, GetParam());
  const std::vector<ViewPose> views = network();
  EXPECT_THROW(b->set_views(views), Error);
  EXPECT_THROW(b->add_view(views[0]), Error);
  CandidateQuery q;
  CandidateResult r;
  EXPECT_THROW(b->evaluate_candidates({&q, 1}, {&r, 1}), Error);
  EXPECT_THROW(b->removal_delta(0), Error);
}

TEST_P(BackendContract, SetupRejectsABadSceneWithTheRightError) {
  MAKE_OR_SKIP(b, make());
  EngineScene scene = town().scene;
  scene.proxy = nullptr;
  EXPECT_THROW(b->setup(scene), Error);
  scene = town().scene;
  scene.options.fov_margin_deg = 200.0;
  EXPECT_THROW(b->setup(scene), ConfigError);
  scene = town().scene;
  scene.options.max_observation_angle_deg = 95.0;
  EXPECT_THROW(b->setup(scene), ConfigError);
  SampleSet bad = town().samples;
  bad.normals[3] = Vec3f(0, 0, 2);
  scene = town().scene;
  scene.samples = &bad;
  try {
    b->setup(scene);
    ADD_FAILURE() << "a sample with a normal that is not unit was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 3"), std::string::npos) << e.what();
  }
}

TEST_P(BackendContract, ViewTableKeepsIdsPosesAndActiveFlags) {
  MAKE_OR_SKIP(b, make_set_up());
  const std::vector<ViewPose> views = network();
  b->set_views(views);
  ASSERT_EQ(b->num_views(), views.size());
  for (std::uint32_t id = 0; id < views.size(); ++id) {
    EXPECT_TRUE(b->is_active(id));
    EXPECT_EQ(b->view(id).position, views[id].position);
  }
  const std::uint32_t added = b->add_view(pose(20, 4, 30, 0, -90));
  EXPECT_EQ(added, views.size());
  EXPECT_TRUE(b->is_active(added));
  const std::uint32_t one[] = {4};
  b->deactivate_views(one);
  EXPECT_FALSE(b->is_active(4));
  EXPECT_EQ(b->figures().num_active_views, views.size());
  const ViewPose moved = pose(21, 19, 28, 45, -80);
  b->activate_views(one, {&moved, 1});
  EXPECT_TRUE(b->is_active(4));
  EXPECT_EQ(b->view(4).position, moved.position);
  EXPECT_EQ(b->view(4).yaw_deg, moved.yaw_deg);
  b->set_views(std::vector<ViewPose>{views[0]});
  EXPECT_EQ(b->num_views(), 1u);
  EXPECT_THROW(b->view(1), Error);
}

TEST_P(BackendContract, BadCallsChangeNothingAndSayWhy) {
  MAKE_OR_SKIP(b, make_set_up());
  b->set_views(network());
  const std::uint32_t inactive[] = {2};
  b->deactivate_views(inactive);
  const double before = b->objective();
  const std::uint32_t missing[] = {50}, active[] = {0}, twice[] = {1, 1};
  const ViewPose p = pose(10, 10, 25, 0, -90);
  EXPECT_THROW(b->deactivate_views(missing), Error);
  EXPECT_THROW(b->deactivate_views(inactive), Error);
  EXPECT_THROW(b->activate_views(active, {&p, 1}), Error);  // already active
  EXPECT_THROW(b->activate_views(inactive, std::vector<ViewPose>{}), Error);  // no pose
  EXPECT_THROW(b->move_views(inactive, {&p, 1}), Error);  // only active views move
  EXPECT_THROW(b->move_views(active, std::vector<ViewPose>{p, p}), Error);
  try {
    b->deactivate_views(twice);
    ADD_FAILURE() << "a view named twice was accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(GetParam() + " backend: deactivate_views: view 1 is named twice"), std::string::npos) << m;
  }
  CandidateQuery q;
  q.position = Vec3d(std::nan(""), 0, 0);
  std::vector<CandidateResult> r(1);
  EXPECT_THROW(b->evaluate_candidates({&q, 1}, r), Error);
  q.position = p.position;
  std::vector<CandidateResult> two(2);
  EXPECT_THROW(b->evaluate_candidates({&q, 1}, two), Error);
  q.moving_view = 2;  // not active
  EXPECT_THROW(b->evaluate_candidates({&q, 1}, r), Error);
  EXPECT_THROW(b->removal_delta(2), Error);
  EXPECT_THROW(b->removal_delta(50), Error);
  EXPECT_EQ(b->objective(), before);
  EXPECT_TRUE(b->is_active(1));
  EXPECT_FALSE(b->is_active(2));
}

// Every ΔO a backend predicts (adding a view, activating one at a searched orientation, removing
// one) is the change it then makes, and its incremental state equals a rebuild.
TEST_P(BackendContract, PredictionsMatchTheChangesAndTheStateARebuild) {
  MAKE_OR_SKIP(b, make_set_up());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(2, 38), z(14, 30), yaw(0, 360), pitch(-90, -40);
  auto random_pose = [&] { return pose(xy(rng), xy(rng), z(rng), yaw(rng), pitch(rng)); };
  std::vector<ViewPose> initial;
  for (int i = 0; i < 5; ++i) initial.push_back(random_pose());
  b->set_views(initial);
  auto check_against_rebuild = [&] {
    std::vector<ViewPose> active;
    for (std::uint32_t id = 0; id < b->num_views(); ++id) {
      if (b->is_active(id)) active.push_back(b->view(id));
    }
    auto fresh = make_set_up();
    fresh->set_views(active);
    EXPECT_NEAR(b->objective(), fresh->objective(), 1e-4 * scale_of(fresh->objective()));
    EXPECT_NEAR(b->objective(), b->figures().objective, 1e-5 * scale_of(b->objective()));
    EXPECT_EQ(b->observation_counts(), fresh->observation_counts());
    const auto h = b->sample_values(), hf = fresh->sample_values();
    for (std::size_t s = 0; s < h.size(); ++s) ASSERT_NEAR(h[s], hf[s], 1e-4) << "sample " << s;
  };
  int changes = 0;
  for (int step = 0; step < 18; ++step) {
    std::vector<std::uint32_t> active, inactive;
    for (std::uint32_t id = 0; id < b->num_views(); ++id) (b->is_active(id) ? active : inactive).push_back(id);
    const int op = static_cast<int>(rng() % 3);
    const double before = b->objective();
    double predicted = 0.0;
    if (op == 0 || active.size() < 2) {  // add a view at a given orientation
      const ViewPose p = random_pose();
      CandidateQuery q{p.position, false, p.yaw_deg, p.pitch_deg};
      CandidateResult r;
      b->evaluate_candidates({&q, 1}, {&r, 1});
      predicted = r.delta_objective;
      b->add_view(p);
    } else if (op == 1 || inactive.empty()) {  // remove one
      const std::uint32_t id = active[rng() % active.size()];
      predicted = b->removal_delta(id);
      b->deactivate_views({&id, 1});
    } else {  // bring one back at a searched orientation
      const std::uint32_t id = inactive[rng() % inactive.size()];
      CandidateQuery q;
      q.position = random_pose().position;
      CandidateResult r;
      b->evaluate_candidates({&q, 1}, {&r, 1});
      EXPECT_GE(r.pose.pitch_deg, -90.0);
      EXPECT_LE(r.pose.pitch_deg, 0.0);
      predicted = r.delta_objective;
      b->activate_views({&id, 1}, {&r.pose, 1});
    }
    EXPECT_NEAR(b->objective() - before, predicted, 1e-3 * scale_of(predicted)) << "step " << step << ", op " << op;
    changes += predicted != 0.0;
    if (step % 6 == 5) check_against_rebuild();
  }
  EXPECT_GT(changes, 10);  // the views do change the objective: the checks are not vacuous
}

// move_views leaves the state that deactivating and then activating leaves.
TEST_P(BackendContract, MoveViewsEqualDeactivatingThenActivating) {
  MAKE_OR_SKIP(a, make_set_up());
  auto b = make_set_up();
  const std::vector<ViewPose> views = network();
  a->set_views(views);
  b->set_views(views);
  const std::vector<std::uint32_t> ids = {1, 4, 6};
  std::vector<ViewPose> poses;
  for (std::uint32_t id : ids) {
    ViewPose p = views[id];
    p.position += Vec3d(3.0, -2.0, 2.0);
    p.yaw_deg += 30.0;
    poses.push_back(p);
  }
  const std::vector<std::uint32_t> counts_before = a->observation_counts();
  a->move_views(ids, poses);
  b->deactivate_views(ids);
  b->activate_views(ids, poses);
  EXPECT_NE(a->observation_counts(), counts_before);  // the views did move
  EXPECT_NEAR(a->objective(), b->objective(), 1e-6 * scale_of(b->objective()));
  EXPECT_EQ(a->observation_counts(), b->observation_counts());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    EXPECT_TRUE(a->is_active(ids[k]));
    EXPECT_EQ(a->view(ids[k]).position, poses[k].position);
  }
}

// A candidate naming a moving view is judged in place as after deactivating that view, and the
// state stays untouched (bit for bit where the backend's specs say so).
TEST_P(BackendContract, MovingViewCandidatesEqualDeactivatingTheViewFirst) {
  MAKE_OR_SKIP(b, make_set_up());
  const std::vector<ViewPose> views = network();
  b->set_views(views);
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
  const double before = b->objective();
  std::vector<CandidateResult> in_place(queries.size()), after(queries.size());
  b->evaluate_candidates(queries, in_place);
  EXPECT_EQ(b->objective(), before);
  EXPECT_TRUE(b->is_active(moving));

  const std::uint32_t ids[] = {moving};
  const double removal = b->removal_delta(moving);
  b->deactivate_views(ids);
  EXPECT_NEAR(b->objective() - before, removal, 1e-6 * before);
  std::vector<CandidateQuery> plain = queries;
  for (CandidateQuery& q : plain) q.moving_view = kNoView;
  b->evaluate_candidates(plain, after);
  const bool exact = b->specs().exact_moving_view_candidates;
  for (std::size_t k = 0; k < queries.size(); ++k) {
    if (exact) {
      EXPECT_EQ(in_place[k].delta_objective, after[k].delta_objective) << "candidate " << k;
    } else {
      EXPECT_NEAR(in_place[k].delta_objective, after[k].delta_objective, 1e-6 * before) << "candidate " << k;
    }
    EXPECT_EQ(in_place[k].pose.yaw_deg, after[k].pose.yaw_deg) << "candidate " << k;
    EXPECT_EQ(in_place[k].pose.pitch_deg, after[k].pose.pitch_deg) << "candidate " << k;
  }
  // Staying put undoes the removal: its ΔO is minus the removal's.
  EXPECT_NEAR(in_place[5].delta_objective, -removal, 1e-6 * before);
  EXPECT_LT(in_place[5].delta_objective, 0.0);
}

TEST_P(BackendContract, CandidatesAreIndependentAndBatchedLikeSingle) {
  MAKE_OR_SKIP(b, make_set_up());
  b->set_views(std::vector<ViewPose>{pose(20, 20, 25, 0, -90), pose(10, 20, 20, 90, -45)});
  std::vector<CandidateQuery> queries;
  for (int i = 0; i < 5; ++i) {
    CandidateQuery q;
    q.position = Vec3d(5 + 7 * i, 25, 18);
    q.search_orientation = i != 2;
    queries.push_back(q);
  }
  std::vector<CandidateResult> batch(queries.size());
  const double before = b->objective();
  b->evaluate_candidates(queries, batch);
  EXPECT_EQ(b->objective(), before);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    CandidateResult one;
    b->evaluate_candidates({&queries[i], 1}, {&one, 1});
    EXPECT_EQ(one.delta_objective, batch[i].delta_objective) << "candidate " << i;
    EXPECT_EQ(one.pose.yaw_deg, batch[i].pose.yaw_deg) << "candidate " << i;
    EXPECT_EQ(one.pose.pitch_deg, batch[i].pose.pitch_deg) << "candidate " << i;
    EXPECT_EQ(one.pose.position, queries[i].position);
    EXPECT_LE(batch[i].delta_objective, 0.0);  // a view never makes O worse
  }
  EXPECT_LT(batch[0].delta_objective, 0.0);
}

TEST_P(BackendContract, FiguresAgreeWithTheState) {
  MAKE_OR_SKIP(b, make_set_up());
  b->set_views(network());
  const EngineFigures f = b->figures();
  const ProgressFigures p = b->progress();
  const auto h = b->sample_values();
  const auto counts = b->observation_counts();
  ASSERT_EQ(h.size(), town().samples.size());
  ASSERT_EQ(counts.size(), h.size());
  EXPECT_NEAR(f.objective, b->objective(), 1e-5 * scale_of(f.objective));
  EXPECT_NEAR(p.objective, b->objective(), 1e-9 * scale_of(p.objective));
  EXPECT_EQ(f.num_samples, h.size());
  EXPECT_EQ(f.num_active_views, network().size());
  const auto unseen = static_cast<std::size_t>(std::count(counts.begin(), counts.end(), 0u));
  EXPECT_EQ(f.num_unseen, unseen);
  EXPECT_EQ(p.num_unseen, unseen);
  EXPECT_LT(unseen, h.size());  // the network sees the town
  EXPECT_NEAR(p.fraction_h_ge_hmax, f.fraction_h_ge_hmax, 1e-9);
  for (std::size_t s = 0; s < h.size(); ++s) {
    EXPECT_GE(h[s], 0.0f);
    if (counts[s] < 2) {
      EXPECT_EQ(h[s], 0.0f) << "sample " << s << " has no pair of views";
    }
  }
}

TEST_P(BackendContract, VisibleSamplesAreSortedWithinReachAndFacing) {
  MAKE_OR_SKIP(b, make_set_up());
  const ViewPose v = pose(20, 8, 25, 0, -60);
  const std::vector<std::uint32_t> seen = b->visible_samples(v);
  ASSERT_GT(seen.size(), 50u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end());
  const SampleSet& s = town().samples;
  const double d_max = town().heuristic->max_distance_m();
  for (std::uint32_t id : seen) {
    ASSERT_LT(id, s.size());
    const Vec3d to_camera = v.position - s.positions[id].cast<double>();
    EXPECT_LE(to_camera.norm(), d_max * (1 + 1e-6)) << "sample " << id;
    EXPECT_GT(to_camera.dot(s.normals[id].cast<double>()), 0.0) << "sample " << id << " faces away";
  }
}

INSTANTIATE_TEST_SUITE_P(AllBackends, BackendContract, ::testing::ValuesIn(backend_names()),
                         [](const ::testing::TestParamInfo<std::string>& backend) { return backend.param; });

}  // namespace
}  // namespace reconplan
