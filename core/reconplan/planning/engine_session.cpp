#include "reconplan/planning/engine_session.h"

#include <chrono>

#include <spdlog/spdlog.h>

#include "reconplan/config/option_schema.h"
#include "reconplan/engine/engine_config.h"
#include "reconplan/geometry/samples.h"
#include "reconplan/geometry/samples_observable.h"
#include "reconplan/scene/scene_config.h"
#include "reconplan/util/error.h"

namespace reconplan {

namespace {

const OptionSchema<SamplingOptions>& sampling_option_schema() {
  static const OptionSchema<SamplingOptions> schema = [] {
    using O = SamplingOptions;
    OptionSchema<O> s;
    s.field("density_per_m2", &O::density_per_m2).range(1e-6, 1e6).with_unit("1/m2")
        .describe("surface samples per m2 of proxy");
    s.field("observable_only", &O::observable_only)
        .describe("leave out samples no camera can see (inside or under other geometry: ground under buildings, "
                  "shared walls)");
    return s;
  }();
  return schema;
}

}  // namespace

ParameterSchema sampling_schema() {
  ParameterSchema s = sampling_option_schema().schema();
  // Not a member's default: 0 stands for the top-level seed, resolved in sampling_options().
  s.integer("seed", 0).min(0).describe("seed of the stratified sampling; 0: the top-level seed");
  return s;
}

SamplingOptions sampling_options(const ParameterSet& p, std::uint64_t fallback_seed) {
  SamplingOptions o = sampling_option_schema().read(p);
  const auto seed = p.get_int("seed");
  o.seed = seed > 0 ? static_cast<std::uint64_t>(seed) : fallback_seed;
  return o;
}

NetworkArea EngineSession::area() const {
  NetworkArea a;
  a.bounds = bounding_box(proxy).cast<double>();
  return a;
}

nlohmann::json EngineSession::describe() const {
  nlohmann::json j;
  j["samples"] = samples.size();
  j["proxy_triangles"] = proxy.num_triangles();
  j["proxy_area_m2"] = surface_area(proxy);
  j["heuristic"] = heuristic_name;
  j["backend"] = backend_name;
  j["backend_description"] = backend->description();
  j["max_distance_m"] = max_distance_m();
  j["camera"] = camera.name;
  j["setup_seconds"] = setup_seconds;
  j["excluded_samples"] = excluded;
  return j;
}

TriangleMesh scene_mesh_from_config(const ConfigNode& root) {
  static const ConfigNode kNull;
  const ConfigNode* node = root.find("scene");
  const UrbanScene scene = make_scene(bind_parameters(scene_schema(), node ? *node : kNull, "scene"));
  return scene.triangle_kinds.empty() ? scene.mesh : sampling_mesh(scene);
}

std::unique_ptr<EngineSession> make_engine_session(TriangleMesh proxy, const Camera& camera,
                                                   const SamplingOptions& sampling, const EngineOptions& options,
                                                   std::shared_ptr<Heuristic> heuristic,
                                                   std::shared_ptr<Backend> backend) {
  if (!heuristic || !backend) throw Error("make_engine_session: a heuristic and a backend are required");
  validate_mesh(proxy, "proxy mesh");
  camera.check();
  const auto t0 = std::chrono::steady_clock::now();
  auto session = std::make_unique<EngineSession>();
  session->proxy = std::move(proxy);
  session->camera = camera;
  session->options = options;
  session->samples = sample_surface(session->proxy, sampling.density_per_m2, sampling.seed, sampling.selection);
  session->excluded = nlohmann::json::object();
  if (sampling.observable_only) {
    const UnobservableSamples hidden = remove_unobservable_samples(session->samples, session->proxy);
    session->excluded["unobservable"] = hidden.removed;
    session->excluded["unobservable_area_m2"] = hidden.removed_area_m2;
    if (hidden.removed > 0)
      spdlog::info("engine: {} samples ({:.1f} m2) lie inside or under other geometry and were left out",
                   hidden.removed, hidden.removed_area_m2);
  }
  if (session->samples.empty()) {
    throw InputError("the proxy (" + std::to_string(session->proxy.num_triangles()) + " triangles, " +
                     std::to_string(surface_area(session->proxy)) + " m2) received no samples at " +
                     std::to_string(sampling.density_per_m2) + " per m2: raise sampling.density_per_m2");
  }
  heuristic->setup(camera);
  session->heuristic = std::move(heuristic);
  EngineScene scene;
  scene.proxy = &session->proxy;
  scene.samples = &session->samples;
  scene.camera = camera;
  scene.heuristic = session->heuristic;
  scene.options = options;
  backend->setup(scene);
  session->backend = std::move(backend);
  session->setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  spdlog::info("engine: {} samples on {} proxy triangles, d_max {:.1f} m, {}", session->samples.size(),
               session->proxy.num_triangles(), session->max_distance_m(), session->backend->description());
  return session;
}

std::unique_ptr<EngineSession> make_engine_session(TriangleMesh proxy, const Camera& camera, const ConfigNode& root,
                                                   const PluginRegistry& registry) {
  static const ConfigNode kNull;
  auto section = [&](const char* key) -> const ConfigNode& {
    const ConfigNode* n = root.find(key);
    return n ? *n : kNull;
  };
  const std::uint64_t seed = root.has("seed") ? static_cast<std::uint64_t>(root.at("seed").as_int()) : 1;
  const SamplingOptions sampling = sampling_options(bind_parameters(sampling_schema(), section("sampling"), "sampling"), seed);
  const EngineOptions options = engine_options(bind_parameters(engine_schema(), section("engine"), "engine"));
  const ConfigNode& hnode = section("heuristic");
  const ConfigNode& bnode = section("backend");
  auto heuristic = registry.create_from_config<Heuristic>(hnode, "heuristic");
  auto backend = registry.create_from_config<Backend>(bnode, "backend");
  auto session = make_engine_session(std::move(proxy), camera, sampling, options, std::move(heuristic), std::move(backend));
  session->heuristic_name = registry.bind_section(PluginKind::Heuristic, hnode, "heuristic").first;
  session->backend_name = registry.bind_section(PluginKind::Backend, bnode, "backend").first;
  return session;
}

}  // namespace reconplan
