#include "reconplan/pipeline/plan_engine.h"

#include "reconplan/engine/engine_config.h"
#include "reconplan/pipeline/backend_selection.h"
#include "reconplan/pipeline/planning_surface.h"
#include "reconplan/scene/scene_config.h"

namespace reconplan {
namespace {

const ConfigNode& section(const ConfigNode& root, const char* key) {
  static const ConfigNode kNull;
  const ConfigNode* node = root.find(key);
  return node ? *node : kNull;
}

}  // namespace

proxy::ProxyOptions plan_proxy_options(const ConfigNode& root) {
  const ParameterSet params = bind_parameters(proxy_schema(), section(root, "proxy"), "proxy");
  const std::filesystem::path file = params.location("path").file;
  std::error_code ec;
  const bool from_file = !file.empty() && std::filesystem::is_regular_file(file, ec);
  return proxy::proxy_options(params, from_file ? file.parent_path() : std::filesystem::path());
}

proxy::Proxy build_plan_proxy(const ConfigNode& root, const proxy::ProxyOptions& options) {
  if (options.source != proxy::ProxySource::NadirCapture) return proxy::build_proxy(options);
  const UrbanScene scene = make_scene(bind_parameters(scene_schema(), section(root, "scene"), "scene"));
  return proxy::build_proxy(options, &scene.mesh);
}

nlohmann::json recorded_proxy_inputs(const proxy::ProxyOptions& options) {
  // absolute() only fails without a working directory; the path is kept as given then.
  const auto absolute = [](const std::filesystem::path& p) {
    std::error_code ec;
    const std::filesystem::path a = std::filesystem::absolute(p, ec);
    return (ec ? p : a).string();
  };
  nlohmann::json inputs = nlohmann::json::object();
  if (!options.path.empty()) inputs["path"] = absolute(options.path);
  if (!options.area_of_interest.empty()) inputs["area_of_interest"] = absolute(options.area_of_interest);
  return inputs;
}

void use_recorded_proxy_inputs(proxy::ProxyOptions& options, const nlohmann::json& recorded) {
  if (!recorded.is_object()) return;
  if (const auto it = recorded.find("path"); it != recorded.end() && it->is_string()) options.path = it->get<std::string>();
  if (const auto it = recorded.find("area_of_interest"); it != recorded.end() && it->is_string())
    options.area_of_interest = it->get<std::string>();
}

std::uint64_t plan_seed(const ConfigNode& root) {
  return root.find("seed") ? static_cast<std::uint64_t>(root.at("seed").as_int()) : 1;
}

std::unique_ptr<EngineSession> make_plan_engine(const ConfigNode& root, const PluginRegistry& registry,
                                                const proxy::Proxy& proxy, const proxy::ProxyOptions& proxy_options,
                                                const Camera& camera) {
  SamplingOptions sampling =
      sampling_options(bind_parameters(sampling_schema(), section(root, "sampling"), "sampling"), plan_seed(root));
  // Only the targets (proxy.targets) inside the area of interest are sampled; everything occludes.
  const std::vector<std::uint8_t> targets = planning_targets(proxy, proxy_options);
  if (!targets.empty()) sampling.selection.triangles = &targets;
  restrict_to_area(sampling.selection, proxy.area_of_interest);
  const EngineOptions engine = engine_options(bind_parameters(engine_schema(), section(root, "engine"), "engine"));
  auto heuristic = registry.create_from_config<Heuristic>(section(root, "heuristic"), "heuristic");
  auto backend = select_backend(registry, section(root, "backend"));
  // Samples go on what a camera can see; the whole closed proxy still occludes (see
  // planning_surface.h). Only height-map proxies carry the artificial bottom and skirt faces.
  return make_engine_session(planning_surface(proxy, proxy_options), camera, sampling, engine, std::move(heuristic),
                             std::move(backend));
}

}  // namespace reconplan
