// Standalone check and benchmark of the cuda backend's BVH and visibility kernels (not a test):
//   reconplan_cuda_ray_bench [--triangles N] [--reps R]
// 1. Correctness: on a small synthetic city, the visible samples of oblique views from the GPU
//    against a brute-force CPU reference (every triangle, double precision).
// 2. Speed: visibility rays per second on a synthetic city of about N triangles (default 1M),
//    for the orientation-search workload (every sample within d_max of each candidate) and the
//    exact-frustum workload, from a nadir grid of candidates.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>

#include "device_buffer.h"
#include "device_scene.h"
#include "reconplan/camera/camera.h"
#include "reconplan/engine/frustum.h"
#include "reconplan/geometry/samples.h"
#include "visibility_pass.h"

using namespace reconplan;
using namespace reconplan::cuda;

namespace {

// A quad subdivided into m × m cells (two triangles each), counter-clockwise seen along `normal`.
void add_grid(TriangleMesh& mesh, const Vec3f& origin, const Vec3f& u, const Vec3f& v, int m) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= m; ++i) mesh.vertices.push_back(origin + u * (float(i) / m) + v * (float(j) / m));
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const int a = base + j * (m + 1) + i, b = a + 1, c = a + m + 1, d = c + 1;
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
}

// A city of 5 × 5 box buildings on a 110 m square (about goth1-like's footprint), every face
// subdivided so that the mesh has about `target` triangles.
TriangleMesh synthetic_city(std::size_t target) {
  const float size = 110.0f, lot = size / 5.0f, footprint = 13.0f;
  const int ground = std::max(2, static_cast<int>(std::sqrt(target * 0.3 / 2.0)));
  const int face = std::max(1, static_cast<int>(std::sqrt(target * 0.7 / (25 * 5 * 2.0))));
  TriangleMesh mesh;
  add_grid(mesh, Vec3f(0, 0, 0), Vec3f(size, 0, 0), Vec3f(0, size, 0), ground);
  std::uint32_t state = 12345;
  auto rnd = [&] { state = state * 1664525u + 1013904223u; return (state >> 8) / float(1 << 24); };
  for (int by = 0; by < 5; ++by)
    for (int bx = 0; bx < 5; ++bx) {
      const float h = 8.0f + 14.0f * rnd();
      const Vec3f o(bx * lot + (lot - footprint) / 2, by * lot + (lot - footprint) / 2, 0.0f);
      const Vec3f X(footprint, 0, 0), Y(0, footprint, 0), Z(0, 0, h);
      add_grid(mesh, o + Z, X, Y, face);                 // roof (up)
      add_grid(mesh, o, X, Z, face);                     // south wall (−y)
      add_grid(mesh, o + X, Y, Z, face);                 // east wall (+x)
      add_grid(mesh, o + X + Y, -X, Z, face);            // north wall (+y)
      add_grid(mesh, o + Y, -Y, Z, face);                // west wall (−x)
    }
  return mesh;
}

std::vector<ViewPose> nadir_grid(float altitude, float spacing, float size) {
  std::vector<ViewPose> views;
  for (float y = spacing / 2; y < size; y += spacing)
    for (float x = spacing / 2; x < size; x += spacing) {
      ViewPose p;
      p.position = Vec3d(x, y, altitude);
      p.yaw_deg = 0.0;
      p.pitch_deg = -90.0;
      views.push_back(p);
    }
  return views;
}

DeviceCandidate to_candidate(const ViewPose& pose, bool use_frustum, std::uint32_t id) {
  DeviceCandidate c{};
  for (int a = 0; a < 3; ++a) c.position[a] = static_cast<float>(pose.position[a]);
  c.view_id = id;
  c.only_open = 0;
  c.region = frustum_region(pose);
  if (!use_frustum) {  // the orientation-search band of the default gimbal range [-90, 0] plus the FOV
    c.region.use_frustum = 0;
    c.region.min_uz = -1.0f;
    c.region.max_uz = 0.45f;
  }
  return c;
}

// The shared visibility rule (engine/visibility_rule.h), on the host.
bool passes_filter(const Vec3f& p, const Vec3f& n, const DeviceCandidate& c, const VisibilityRules& r, float& d) {
  return passes_visibility_tests(p.x() - c.position[0], p.y() - c.position[1], p.z() - c.position[2], n.x(), n.y(),
                                 n.z(), r.limits, c.region, d);
}

// Brute force: does the segment a → b cross any triangle? Also reports how close the nearest
// decision was (barycentric or segment-parameter margin) so that near-ties can be told apart.
bool segment_blocked(const TriangleMesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double& margin) {
  const Eigen::Vector3d d = b - a;
  margin = 1e30;
  for (const Vec3i& t : mesh.triangles) {
    const Eigen::Vector3d v0 = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d e1 = mesh.vertices[t[1]].cast<double>() - v0, e2 = mesh.vertices[t[2]].cast<double>() - v0;
    const Eigen::Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-30) continue;
    const Eigen::Vector3d s = a - v0;
    const double u = s.dot(p) / det;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det, w = e2.dot(q) / det;
    const double m = std::min({u, v, 1.0 - u - v, w, 1.0 - w});
    if (std::abs(m) < std::abs(margin)) margin = m;
    if (u >= 0 && v >= 0 && u + v <= 1 && w >= 0 && w <= 1) return true;
  }
  return false;
}

int check_correctness() {
  const TriangleMesh mesh = synthetic_city(20000);
  const SampleSet samples = sample_surface(mesh, 4.0, 7);
  DeviceScene scene(mesh, samples);
  Camera camera;
  VisibilityRules rules;
  rules.limits.frustum = frustum_shape(camera, 1.0);
  std::vector<ViewPose> views;
  for (int k = 0; k < 4; ++k) {
    ViewPose p;
    p.position = Vec3d(20.0 + 25.0 * k, 30.0 + 12.0 * k, 28.0);
    p.yaw_deg = 90.0 * k + 20.0;
    p.pitch_deg = -40.0;
    views.push_back(p);
  }
  std::vector<DeviceCandidate> cands;
  for (std::size_t k = 0; k < views.size(); ++k) cands.push_back(to_candidate(views[k], true, k));
  DeviceBuffer<DeviceCandidate> d_cands;
  d_cands.upload(cands, "candidates");
  SyncProfile profile;
  VisibilityPass pass(scene, 1u << 20, profile);
  std::vector<std::vector<std::uint32_t>> gpu(views.size());
  pass.run(d_cands.data(), cands.size(), rules, nullptr, [&](const VisibleGroup& g) {
    const std::uint32_t n = g.num_queries;
    std::vector<RayGainQuery> hq(n);
    std::vector<std::uint32_t> hc(n);
    check_cuda(cudaMemcpy(hq.data(), g.queries, n * sizeof(RayGainQuery), cudaMemcpyDeviceToHost), "copy");
    check_cuda(cudaMemcpy(hc.data(), g.candidate, n * sizeof(std::uint32_t), cudaMemcpyDeviceToHost), "copy");
    for (std::uint32_t i = 0; i < n; ++i) gpu[hc[i]].push_back(scene.external(hq[i].sample));
  });
  std::size_t total = 0, mismatches = 0, near_ties = 0;
  for (std::size_t k = 0; k < views.size(); ++k) {
    std::sort(gpu[k].begin(), gpu[k].end());
    std::vector<char> ref(samples.size(), 0);
    std::vector<double> margin(samples.size(), 1e30);
    tbb::parallel_for(std::size_t(0), samples.size(), [&](std::size_t s) {
      const Vec3f& p = samples.positions[s];
      const Vec3f& n = samples.normals[s];
      float d = 0.0f;
      if (!passes_filter(p, n, cands[k], rules, d)) return;
      const Eigen::Vector3d a(cands[k].position[0], cands[k].position[1], cands[k].position[2]);
      const Eigen::Vector3d b = a + (p.cast<double>() - a) * (1.0 - rules.ray_epsilon_m / d);
      ref[s] = !segment_blocked(mesh, a, b, margin[s]);
    });
    std::vector<char> got(samples.size(), 0);
    for (std::uint32_t s : gpu[k]) got[s] = 1;
    for (std::size_t s = 0; s < samples.size(); ++s) {
      total += ref[s];
      if (ref[s] != got[s]) {
        ++mismatches;
        if (std::abs(margin[s]) < 1e-5) ++near_ties;
      }
    }
    std::printf("view %zu: %zu visible on the GPU\n", k, gpu[k].size());
  }
  std::printf("correctness: %zu triangles, %zu samples, %zu visible (reference), %zu mismatches, %zu of them "
              "near-ties (|margin| < 1e-5)\n",
              mesh.num_triangles(), samples.size(), total, mismatches, near_ties);
  return mismatches == near_ties ? 0 : 1;
}

void benchmark(std::size_t target, int reps) {
  const auto t0 = std::chrono::steady_clock::now();
  const TriangleMesh mesh = synthetic_city(target);
  const SampleSet samples = sample_surface(mesh, 25.0, 1);
  const auto t1 = std::chrono::steady_clock::now();
  DeviceScene scene(mesh, samples);
  const auto t2 = std::chrono::steady_clock::now();
  std::printf("benchmark scene: %zu triangles, %zu samples (built in %.2f s); BVH %zu nodes, depth %d, SAH %.1f, "
              "built in %.2f s; setup with upload %.2f s\n",
              mesh.num_triangles(), samples.size(), std::chrono::duration<double>(t1 - t0).count(),
              scene.build_figures().bvh_nodes, scene.build_figures().bvh_depth, scene.build_figures().bvh_sah_cost,
              scene.build_figures().bvh_build_s, std::chrono::duration<double>(t2 - t1).count());
  Camera camera;
  VisibilityRules rules;
  rules.limits.frustum = frustum_shape(camera, 1.0);
  const std::vector<ViewPose> views = nadir_grid(30.0f, 5.0f, 110.0f);
  SyncProfile profile;
  VisibilityPass pass(scene, 1u << 24, profile);
  for (int use_frustum = 0; use_frustum <= 1; ++use_frustum) {
    std::vector<DeviceCandidate> cands;
    for (std::size_t k = 0; k < views.size(); ++k) cands.push_back(to_candidate(views[k], use_frustum, k));
    DeviceBuffer<DeviceCandidate> d_cands;
    d_cands.upload(cands, "candidates");
    std::vector<double> rates, times;
    unsigned long long visible = 0, rays = 0;
    for (int r = 0; r < reps + 1; ++r) {
      const unsigned long long rays_before = pass.rays_traced();
      visible = 0;
      const auto s = std::chrono::steady_clock::now();
      pass.run(d_cands.data(), cands.size(), rules, nullptr, [&](const VisibleGroup& g) { visible += g.num_queries; });
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - s).count();
      rays = pass.rays_traced() - rays_before;
      if (r > 0) {  // the first run warms up
        rates.push_back(rays / dt);
        times.push_back(dt);
      }
    }
    std::sort(rates.begin(), rates.end());
    std::sort(times.begin(), times.end());
    std::printf("%s: %zu candidates, %.1f M rays, %.1f M visible, median %.4f s per pass -> %.3g rays/s "
                "(min %.3g, max %.3g), device memory peak %.0f MiB\n",
                use_frustum ? "exact frustum  " : "reach (search) ", views.size(), rays / 1e6, visible / 1e6,
                times[times.size() / 2], rates[rates.size() / 2], rates.front(), rates.back(),
                DeviceMemoryTally::peak().load() / 1048576.0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t triangles = 1000000;
  int reps = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--triangles")) triangles = std::stoul(argv[i + 1]);
    if (!std::strcmp(argv[i], "--reps")) reps = std::stoi(argv[i + 1]);
  }
  try {
    cudaDeviceProp prop{};
    check_cuda(cudaGetDeviceProperties(&prop, 0), "cudaGetDeviceProperties");
    std::printf("device: %s, %d SMs, %.0f MiB\n", prop.name, prop.multiProcessorCount,
                prop.totalGlobalMem / 1048576.0);
    const int status = check_correctness();
    benchmark(triangles, reps);
    return status;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
