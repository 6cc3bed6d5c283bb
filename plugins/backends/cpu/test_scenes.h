#pragma once
// Tiny hand-built scenes and an engine around them for the cpu backend's tests.
#include <memory>

#include "cpu_backend.h"
#include "reconplan/engine/pair_heuristic.h"
#include "reconplan/geometry/samples.h"
#include "../../heuristics/smith2018/smith2018_math.h"

namespace reconplan::cpu::testing {

/// An n × n grid of triangles spanning corner + [0,1]·e1 + [0,1]·e2, normal along e1 × e2.
inline TriangleMesh quad(const Vec3f& corner, const Vec3f& e1, const Vec3f& e2, int n = 1) {
  TriangleMesh m;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) m.vertices.push_back(corner + e1 * (float(i) / n) + e2 * (float(j) / n));
  }
  auto id = [n](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      m.triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return m;
}

/// A closed box with outward normals.
inline TriangleMesh box(const Vec3f& lo, const Vec3f& hi) {
  const Vec3f d = hi - lo;
  const Vec3f ex(d.x(), 0, 0), ey(0, d.y(), 0), ez(0, 0, d.z());
  TriangleMesh m;
  append_mesh(m, quad(lo, ey, ex));                        // bottom, −z
  append_mesh(m, quad(Vec3f(lo.x(), lo.y(), hi.z()), ex, ey));  // top, +z
  append_mesh(m, quad(lo, ez, ey));                        // −x
  append_mesh(m, quad(Vec3f(hi.x(), lo.y(), lo.z()), ey, ez));  // +x
  append_mesh(m, quad(lo, ex, ez));                        // −y
  append_mesh(m, quad(Vec3f(lo.x(), hi.y(), lo.z()), ez, ex));  // +y
  return m;
}

/// Ground 40 × 40 m around the origin and one 8 × 8 × 10 m building at its centre.
inline TriangleMesh town() {
  TriangleMesh m = quad(Vec3f(-20, -20, 0), Vec3f(40, 0, 0), Vec3f(0, 40, 0), 4);
  append_mesh(m, box(Vec3f(-4, -4, 0), Vec3f(4, 4, 10)));
  return m;
}

/// smith2018's pair function as a heuristic compiled into the test (plugins are separate objects).
class TestHeuristic final : public PairHeuristic<smith2018::Pair> {
 public:
  explicit TestHeuristic(double max_distance_m) : d_max_(max_distance_m) {}
  void setup(const Camera&) override {
    smith2018::Pair pair;
    pair.params.inv_max_distance = static_cast<float>(1.0 / d_max_);
    set_pair(pair, d_max_);
  }

 private:
  double d_max_;
};

struct Engine {
  TriangleMesh mesh;
  SampleSet samples;
  std::shared_ptr<Heuristic> heuristic;
  std::unique_ptr<CpuBackend> backend;
};

inline std::unique_ptr<CpuBackend> make_backend(const Engine& e, const EngineOptions& options, const Camera& camera,
                                                const std::string& occlusion = "stream") {
  ParameterSet params = default_parameters(CpuBackend::schema(), "backend 'cpu'");
  params.set("occlusion", occlusion, SourceLocation{"test", 1, 1}, true);
  auto backend = std::make_unique<CpuBackend>(params);
  EngineScene scene;
  scene.proxy = &e.mesh;
  scene.samples = &e.samples;
  scene.camera = camera;
  scene.heuristic = e.heuristic;
  scene.options = options;
  backend->setup(scene);
  return backend;
}

inline std::unique_ptr<Engine> make_engine(TriangleMesh mesh, double density, double d_max,
                                           const EngineOptions& options = {}, const Camera& camera = {}) {
  auto e = std::make_unique<Engine>();
  e->mesh = std::move(mesh);
  e->samples = sample_surface(e->mesh, density, 7);
  auto h = std::make_shared<TestHeuristic>(d_max);
  h->setup(camera);
  e->heuristic = h;
  e->backend = make_backend(*e, options, camera);
  return e;
}

}  // namespace reconplan::cpu::testing
