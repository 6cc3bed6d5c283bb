#include "reconplan/pipeline/plan_engine.h"

#include "reconplan/engine/engine_config.h"
#include "reconplan/pipeline/backend_selection.h"
#include "reconplan/pipeline/planning_surface.h"

namespace reconplan {
namespace {

const ConfigNode& section(const ConfigNode& root, const char* key) {
  static const ConfigNode kNull;
  const ConfigNode* node = root.find(key);
  return node ? *node : kNull;
}

}  // namespace

std::uint64_t plan_seed(const ConfigNode& root) {
  return root.find("seed") ? static_cast<std::uint64_t>(root.at("seed").as_int()) : 1;
}

std::unique_ptr<EngineSession> make_plan_engine(const ConfigNode& root, const PluginRegistry& registry,
                                                const proxy::Proxy& proxy, const proxy::ProxyOptions& proxy_options,
                                                const Camera& camera) {
  const SamplingOptions sampling =
      sampling_options(bind_parameters(sampling_schema(), section(root, "sampling"), "sampling"), plan_seed(root));
  const EngineOptions engine = engine_options(bind_parameters(engine_schema(), section(root, "engine"), "engine"));
  auto heuristic = registry.create_from_config<Heuristic>(section(root, "heuristic"), "heuristic");
  auto backend = select_backend(registry, section(root, "backend"));
  // Samples go on what a camera can see; the whole closed proxy still occludes (see
  // planning_surface.h). Only height-map proxies carry the artificial bottom and skirt faces.
  return make_engine_session(planning_surface(proxy, proxy_options), camera, sampling, engine, std::move(heuristic),
                             std::move(backend));
}

}  // namespace reconplan
