// cuda backend: error paths (run everywhere, no GPU needed) and parity with the cpu backend
// (run where a usable device exists, skipped with the reason elsewhere): the same visible samples
// per view (ties at the frustum edge, d_max or grazing occluders counted and reported), O within
// 1e-4 relative, the same orientation choice within one histogram bin, and incremental updates,
// moves and moving-view candidates that agree with the cpu backend's. What every backend must do
// on its own (view table, argument checks, predictions against the changes they make) is the
// contract suite's (tests/backends), which runs this backend too.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <numbers>

#include <gtest/gtest.h>

#include "reconplan/engine/backend.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/engine/icosphere.h"
#include "reconplan/geometry/samples.h"
#include "reconplan/plugin/plugin_registry.h"
#include "reconplan/util/error.h"
#if defined(RECONPLAN_WITH_CUDA)
#include "cuda_check.h"
#include "device_status.h"
#endif

namespace reconplan::cuda {
namespace {

/// The cuda backend on `device`, as the pipeline loads it (the plugin from the build tree).
std::shared_ptr<Backend> make_cuda(PluginRegistry& registry, int device = 0) {
  const PluginInfo* info = registry.find(PluginKind::Backend, "cuda");
  if (!info) throw Error("the cuda tests need the cuda plugin built next to this test");
  ParameterSet p = default_parameters(info->schema, "backend 'cuda'");
  p.set("device", std::int64_t{device}, SourceLocation{"test", 1, 1}, true);
  return registry.create<Backend>("cuda", p);
}

/// Empty if a device is usable, else why not (the reason every GPU test skips with).
std::string no_device_reason() {
  PluginRegistry registry = PluginRegistry::discover();
  try {
    make_cuda(registry);
    return {};
  } catch (const DeviceError& e) {
    return e.what();
  }
}

#define REQUIRE_DEVICE()                                                            \
  do {                                                                              \
    const std::string why = no_device_reason();                                     \
    if (!why.empty()) GTEST_SKIP() << "no usable CUDA device: " << why;             \
  } while (0)

// ------------------------------------------------------------------------------------------------
TEST(CudaErrors, AMissingDeviceIsOneDeviceErrorWithCauseAndFix) {
  PluginRegistry registry = PluginRegistry::discover();
  try {
    make_cuda(registry, 63);
    FAIL() << "constructing the cuda backend on device 63 should fail";
  } catch (const DeviceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cuda backend"), std::string::npos) << m;
    // Either the device does not exist (GPU machine) or there is no device / driver / CUDA code.
    const bool cause = m.find("does not exist") != std::string::npos || m.find("no CUDA device") != std::string::npos ||
                       m.find("driver") != std::string::npos || m.find("no CUDA code") != std::string::npos;
    EXPECT_TRUE(cause) << m;
    const bool fix = m.find("backend.device") != std::string::npos || m.find("backend: cpu") != std::string::npos;
    EXPECT_TRUE(fix) << m;
  }
}

#if defined(RECONPLAN_WITH_CUDA)
TEST(CudaErrors, RuntimeErrorsNameTheCauseAndTheFix) {
  const std::string oom = describe_cuda_error(cudaErrorMemoryAllocation, "allocating 9000 MiB for lists");
  EXPECT_NE(oom.find("device memory exhausted"), std::string::npos) << oom;
  EXPECT_NE(oom.find("9000 MiB"), std::string::npos) << oom;
  EXPECT_NE(oom.find("density_per_m2"), std::string::npos) << oom;
  const std::string driver = describe_cuda_error(cudaErrorInsufficientDriver, "starting");
  EXPECT_NE(driver.find("driver is too old"), std::string::npos) << driver;
  EXPECT_NE(driver.find("update the NVIDIA driver"), std::string::npos) << driver;
  const std::string none = describe_cuda_error(cudaErrorNoDevice, "starting");
  EXPECT_NE(none.find("no CUDA device"), std::string::npos) << none;
  EXPECT_NE(none.find("backend: cpu"), std::string::npos) << none;
  EXPECT_THROW(check_cuda(cudaErrorMemoryAllocation, "x"), DeviceError);
  EXPECT_NO_THROW(check_cuda(cudaSuccess, "x"));
}
#endif

// ------------------------------------------------------------------------------------------------
// A small town: 60 × 60 m ground, four buildings, one of them with a canopy (an overhang).
TriangleMesh quad(const Vec3f& corner, const Vec3f& e1, const Vec3f& e2, int n) {
  TriangleMesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) m.vertices.push_back(corner + e1 * (float(i) / n) + e2 * (float(j) / n));
  auto id = [n](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      m.triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return m;
}

TriangleMesh box(const Vec3f& lo, const Vec3f& hi) {
  const Vec3f d = hi - lo, ex(d.x(), 0, 0), ey(0, d.y(), 0), ez(0, 0, d.z());
  TriangleMesh m;
  append_mesh(m, quad(lo, ey, ex, 2));
  append_mesh(m, quad(Vec3f(lo.x(), lo.y(), hi.z()), ex, ey, 2));
  append_mesh(m, quad(lo, ez, ey, 2));
  append_mesh(m, quad(Vec3f(hi.x(), lo.y(), lo.z()), ey, ez, 2));
  append_mesh(m, quad(lo, ex, ez, 2));
  append_mesh(m, quad(Vec3f(lo.x(), hi.y(), lo.z()), ez, ex, 2));
  return m;
}

// The town's buildings (lo, hi corners); the last is a canopy with free space beneath.
const std::pair<Vec3f, Vec3f> kBuildings[] = {{Vec3f(-18, -16, 0), Vec3f(-6, -4, 14)},
                                              {Vec3f(6, -18, 0), Vec3f(16, -6, 9)},
                                              {Vec3f(-15, 6, 0), Vec3f(-3, 16, 20)},
                                              {Vec3f(5, 5, 0), Vec3f(17, 17, 11)},
                                              {Vec3f(-3, 8, 3), Vec3f(3, 14, 3.4f)}};

TriangleMesh town() {
  TriangleMesh m = quad(Vec3f(-30, -30, 0), Vec3f(60, 0, 0), Vec3f(0, 60, 0), 6);
  for (const auto& [lo, hi] : kBuildings) append_mesh(m, box(lo, hi));
  return m;
}

/// p, or p lifted 4 m above a building it touches: a camera on a wall has no parity to check
/// (each ray tracer resolves rays that start on a surface its own way).
Vec3d clear_of_buildings(Vec3d p) {
  for (const auto& [lo, hi] : kBuildings) {
    const bool over = p.x() >= lo.x() - 0.5 && p.x() <= hi.x() + 0.5 && p.y() >= lo.y() - 0.5 && p.y() <= hi.y() + 0.5;
    if (over && p.z() <= hi.z() + 0.5) p.z() = hi.z() + 4.0;
  }
  return p;
}

ViewPose pose(double x, double y, double z, double yaw, double pitch) {
  ViewPose p;
  p.position = Vec3d(x, y, z);
  p.yaw_deg = yaw;
  p.pitch_deg = pitch;
  return p;
}

std::vector<ViewPose> network() {
  std::vector<ViewPose> v;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) v.push_back(pose(-21 + 14 * i, -21 + 14 * j, 32, 90.0 * ((i + j) % 4), -60 - 10 * (i % 3)));
  v.push_back(pose(0, -28, 8, 0, -15));
  v.push_back(pose(28, 0, 10, 270, -20));
  return v;
}

struct Engines {
  TriangleMesh mesh;
  SampleSet samples;
  PluginRegistry registry;
  std::shared_ptr<Heuristic> heuristic;
  std::shared_ptr<Backend> cpu;
  std::shared_ptr<Backend> cuda;
  EngineOptions options;
};

std::unique_ptr<Engines> make_engines() {
  auto e = std::make_unique<Engines>();
  e->mesh = town();
  e->samples = sample_surface(e->mesh, 4.0, 5);
  e->registry = PluginRegistry::discover();
  const PluginInfo* h = e->registry.find(PluginKind::Heuristic, "smith2018");
  const PluginInfo* c = e->registry.find(PluginKind::Backend, "cpu");
  if (!h || !c) throw Error("the parity tests need the smith2018 and cpu plugins built next to this test");
  ParameterSet hp = default_parameters(h->schema, "heuristic 'smith2018'");
  hp.set("max_distance_m", 40.0, SourceLocation{"test", 1, 1}, true);
  e->heuristic = e->registry.create<Heuristic>("smith2018", hp);
  Camera camera;
  e->heuristic->setup(camera);
  EngineScene scene;
  scene.proxy = &e->mesh;
  scene.samples = &e->samples;
  scene.camera = camera;
  scene.heuristic = e->heuristic;
  scene.options = e->options;
  e->cpu = e->registry.create<Backend>("cpu", default_parameters(c->schema, "backend 'cpu'"));
  e->cpu->setup(scene);
  e->cuda = make_cuda(e->registry);
  e->cuda->setup(scene);
  return e;
}

std::size_t symmetric_difference(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  std::vector<std::uint32_t> d;
  std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(d));
  return d.size();
}

double relative(double a, double b) { return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-12}); }

TEST(CudaParity, SameVisibleSamplesPerView) {
  REQUIRE_DEVICE();
  auto e = make_engines();
  std::size_t visible = 0, ties = 0;
  for (const ViewPose& v : network()) {
    const auto a = e->cpu->visible_samples(v), b = e->cuda->visible_samples(v);
    visible += a.size();
    const std::size_t d = symmetric_difference(a, b);
    ties += d;
    // Differences can only be ties (a sample on the frustum edge, at d_max, or a grazing ray).
    EXPECT_LE(d, 2 + a.size() / 500) << "view at " << v.position.transpose();
  }
  std::printf("visible samples: %zu over %zu views, %zu differ (ties)\n", visible, network().size(), ties);
  RecordProperty("visible_samples", static_cast<int>(visible));
  RecordProperty("ties", static_cast<int>(ties));
  EXPECT_GT(visible, 5000u);  // the views do see the town
}

TEST(CudaParity, SameObjectiveAndReconstructability) {
  REQUIRE_DEVICE();
  auto e = make_engines();
  const auto views = network();
  e->cpu->set_views(views);
  e->cuda->set_views(views);
  EXPECT_LT(relative(e->cpu->objective(), e->cuda->objective()), 1e-4)
      << e->cpu->objective() << " vs " << e->cuda->objective();
  const EngineFigures fc = e->cpu->figures(), fg = e->cuda->figures();
  EXPECT_NEAR(double(fc.num_unseen), double(fg.num_unseen), 5.0 + 1e-3 * fc.num_samples);
  EXPECT_LT(relative(fc.objective, fg.objective), 1e-4);
  const auto hc = e->cpu->sample_values(), hg = e->cuda->sample_values();
  const auto cc = e->cpu->observation_counts(), cg = e->cuda->observation_counts();
  ASSERT_EQ(hc.size(), hg.size());
  std::size_t differing = 0;
  for (std::size_t s = 0; s < hc.size(); ++s) {
    if (cc[s] != cg[s]) {
      ++differing;  // a visibility tie in one of the views
      continue;
    }
    EXPECT_NEAR(hc[s], hg[s], 1e-4f * std::max(1.0f, hc[s])) << "sample " << s;
  }
  std::printf("O: cpu %.6f, cuda %.6f; %zu of %zu samples differ in their view count (ties)\n", fc.objective,
              fg.objective, differing, hc.size());
  EXPECT_LT(differing, 20u + hc.size() / 500);
  // Not a vacuous comparison: the network's pairs give the samples real h (0.0226 on average with
  // this sparse network, d_max 40 m from 32 m up; measured on an H100, 2026-12-12).
  EXPECT_GT(fc.mean_h, 0.01);
}

TEST(CudaParity, SameCandidateEvaluationsAndOrientations) {
  REQUIRE_DEVICE();
  auto e = make_engines();
  auto views = network();
  e->cpu->set_views(views);
  e->cuda->set_views(views);
  std::vector<CandidateQuery> q;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j) {
      CandidateQuery c;
      c.position = clear_of_buildings(Vec3d(-24 + 12 * i, -20 + 13 * j, 18 + 4 * ((i + j) % 3)));
      c.search_orientation = (i + j) % 4 != 0;
      c.yaw_deg = 45.0 * j;
      c.pitch_deg = -50.0;
      q.push_back(c);
    }
  std::vector<CandidateResult> rc(q.size()), rg(q.size());
  e->cpu->evaluate_candidates(q, rc);
  e->cuda->evaluate_candidates(q, rg);
  const Icosphere sphere(e->options.histogram_subdivisions);
  const double bin = 2.0 * sphere.max_bin_radius_rad();
  std::size_t same_orientation = 0, without_gain = 0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    // A candidate that gains (next to) nothing has no orientation to agree on: which near-empty
    // direction wins depends on a few samples at h_max's edge. Its ΔO must still agree.
    const double tie = 10.0 * (2 + rc[k].visible_samples / 500);
    if (q[k].search_orientation && std::abs(rc[k].delta_objective) <= tie) {
      ++without_gain;
      EXPECT_LE(std::abs(rc[k].delta_objective - rg[k].delta_objective), tie) << "candidate " << k;
      continue;
    }
    const double angle = std::acos(std::clamp(rc[k].pose.forward().dot(rg[k].pose.forward()), -1.0, 1.0));
    EXPECT_LE(angle, bin + 1e-9) << "candidate " << k << ": cpu yaw/pitch " << rc[k].pose.yaw_deg << "/"
                                 << rc[k].pose.pitch_deg << ", cuda " << rg[k].pose.yaw_deg << "/"
                                 << rg[k].pose.pitch_deg;
    const bool same = rc[k].pose.yaw_deg == rg[k].pose.yaw_deg && rc[k].pose.pitch_deg == rg[k].pose.pitch_deg;
    same_orientation += same;
    if (same) {
      // The same pose: ΔO agrees up to visibility ties (a few samples of at most h_max² + λ each).
      EXPECT_LE(std::abs(rc[k].delta_objective - rg[k].delta_objective),
                1e-4 * std::abs(rc[k].delta_objective) + 10.0 * (2 + rc[k].visible_samples / 500))
          << "candidate " << k;
      EXPECT_NEAR(double(rc[k].visible_samples), double(rg[k].visible_samples), 2.0 + rc[k].visible_samples / 500.0);
    } else {
      // A near-tie between orientations: the GPU's choice must be about as good.
      EXPECT_LE(rg[k].delta_objective, rc[k].delta_objective + 0.05 * std::abs(rc[k].delta_objective) + 1.0);
    }
  }
  std::printf("candidates: %zu, %zu without gain, identical orientation for %zu (one histogram bin: %.1f deg)\n",
              q.size(), without_gain, same_orientation, bin * 180.0 / std::numbers::pi);
  EXPECT_LE(without_gain, q.size() / 4);
  EXPECT_GE(same_orientation, (q.size() - without_gain) * 3 / 4);
}

TEST(CudaParity, IncrementalUpdatesMatchARebuildAndTheirPredictions) {
  REQUIRE_DEVICE();
  auto e = make_engines();
  auto views = network();
  e->cuda->set_views(views);
  e->cpu->set_views(views);
  for (std::uint32_t id : {2u, 7u, 11u}) {
    const double predicted = e->cuda->removal_delta(id);
    const double before = e->cuda->objective();
    e->cuda->deactivate_views({&id, 1});
    EXPECT_NEAR(e->cuda->objective() - before, predicted, 1e-3 * std::max(1.0, std::abs(predicted)));
    e->cpu->deactivate_views({&id, 1});
    // Move the view and check the predicted ΔO of the new pose against the change it makes.
    CandidateQuery c;
    c.position = views[id].position + Vec3d(3.0, -2.0, 1.0);
    std::vector<CandidateResult> r(1);
    e->cuda->evaluate_candidates({&c, 1}, r);
    const double o = e->cuda->objective();
    e->cuda->activate_views({&id, 1}, {&r[0].pose, 1});
    EXPECT_NEAR(e->cuda->objective() - o, r[0].delta_objective, 1e-3 * std::max(1.0, std::abs(r[0].delta_objective)));
    e->cpu->activate_views({&id, 1}, {&r[0].pose, 1});
    views[id] = r[0].pose;
  }
  const double incremental = e->cuda->objective();
  EXPECT_LT(relative(incremental, e->cpu->objective()), 1e-4);
  e->cuda->set_views(views);
  EXPECT_LT(relative(incremental, e->cuda->objective()), 1e-5);
  // add_view appends an active view.
  const std::uint32_t id = e->cuda->add_view(pose(0, 0, 30, 0, -90));
  EXPECT_EQ(id, views.size());
  EXPECT_TRUE(e->cuda->is_active(id));
  EXPECT_LT(e->cuda->objective(), incremental);
}

// move_views on the device (one update for removal and addition) leaves the state that
// deactivating and then activating leaves on the cpu.
TEST(CudaParity, MovesMatchTheCpuBackend) {
  REQUIRE_DEVICE();
  auto e = make_engines();
  auto views = network();
  e->cuda->set_views(views);
  e->cpu->set_views(views);
  const std::vector<std::uint32_t> ids = {1, 6, 12, 17};
  std::vector<ViewPose> poses;
  for (std::uint32_t id : ids) {
    ViewPose p = views[id];
    p.position = clear_of_buildings(p.position + Vec3d(4.0, -3.0, 2.0));
    p.yaw_deg += 30.0;
    poses.push_back(p);
    views[id] = p;
  }
  const double before = e->cuda->objective();
  e->cuda->move_views(ids, poses);
  e->cpu->deactivate_views(ids);
  e->cpu->activate_views(ids, poses);
  EXPECT_NE(e->cuda->objective(), before);
  EXPECT_LT(relative(e->cuda->objective(), e->cpu->objective()), 1e-4);
  EXPECT_EQ(e->cuda->observation_counts(), e->cpu->observation_counts());
}

// Moves judged in place (CandidateQuery::moving_view) agree across the backends.
TEST(CudaParity, MovingViewCandidatesMatchTheCpuBackend) {
  REQUIRE_DEVICE();
  auto e = make_engines();
  const auto views = network();
  e->cpu->set_views(views);
  e->cuda->set_views(views);
  const std::uint32_t moving = 5;
  std::vector<CandidateQuery> q;
  for (int k = 0; k < 8; ++k) {
    CandidateQuery c;
    c.position = views[moving].position + Vec3d(2.0 * (k % 4) - 3.0, 1.5 * (k / 4), k - 3.0);
    c.search_orientation = k % 2 == 0;
    c.yaw_deg = 45.0 * k;
    c.pitch_deg = -60.0;
    c.moving_view = moving;
    q.push_back(c);
  }
  std::vector<CandidateResult> gpu_in_place(q.size()), cpu_in_place(q.size());
  e->cuda->evaluate_candidates(q, gpu_in_place);
  e->cpu->evaluate_candidates(q, cpu_in_place);
  std::size_t compared = 0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (gpu_in_place[k].pose.yaw_deg == cpu_in_place[k].pose.yaw_deg &&
        gpu_in_place[k].pose.pitch_deg == cpu_in_place[k].pose.pitch_deg) {
      EXPECT_LE(std::abs(gpu_in_place[k].delta_objective - cpu_in_place[k].delta_objective),
                1e-4 * std::abs(cpu_in_place[k].delta_objective) + 10.0 * (2 + cpu_in_place[k].visible_samples / 500))
          << "candidate " << k;
      ++compared;
    }
  }
  EXPECT_GE(compared, q.size() / 2);  // most choose the same orientation: the comparison is not vacuous
}

TEST(CudaParity, ClosestHitsAgreeWithTheCpuBackend) {
  REQUIRE_DEVICE();
  auto e = make_engines();
  std::vector<Ray> rays;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      Ray r;
      r.origin = Vec3f(-29.0f + 1.45f * i, -29.0f + 1.45f * j, 40.0f);
      r.direction = Vec3f(0.1f, -0.05f, -1.0f);
      rays.push_back(r);
    }
  std::vector<Hit> a(rays.size()), b(rays.size());
  e->cpu->intersect(rays, a);
  e->cuda->intersect(rays, b);
  std::size_t hits = 0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    ASSERT_EQ(a[k].hit(), b[k].hit()) << "ray " << k;
    if (!a[k].hit()) continue;
    ++hits;
    EXPECT_NEAR(a[k].t, b[k].t, 1e-3f * a[k].t);
  }
  EXPECT_GT(hits, rays.size() / 2);
}

}  // namespace
}  // namespace reconplan::cuda
