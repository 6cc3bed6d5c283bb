#pragma once
// The engine a plan optimises against: samples on the planning surface of the proxy
// (planning_surface.h), the configured heuristic and the selected backend (backend_selection.h),
// seeded by the config. `reconplan plan` and `reconplan evaluate PLAN_DIR` both build it here, so
// an evaluation of a plan scores exactly the samples the plan optimised.
#include <memory>

#include <nlohmann/json.hpp>

#include "reconplan/camera/camera.h"
#include "reconplan/config/config_node.h"
#include "reconplan/planning/engine_session.h"
#include "reconplan/plugin/plugin_registry.h"
#include "reconplan/proxy/proxy_builder.h"

namespace reconplan {

/// The proxy's input files as absolute paths (summary.json "proxy_inputs"): the resolved
/// config.yaml keeps paths as the user wrote them, relative to a config or working directory
/// that a later `reconplan evaluate PLAN_DIR` may not share.
nlohmann::json recorded_proxy_inputs(const proxy::ProxyOptions& options);
/// The input paths of `options` replaced by those a plan recorded (recorded_proxy_inputs).
void use_recorded_proxy_inputs(proxy::ProxyOptions& options, const nlohmann::json& recorded);

/// The `proxy` section of `root`, relative paths resolved against the config file that set them
/// (the working directory for --set values).
proxy::ProxyOptions plan_proxy_options(const ConfigNode& root);

/// The proxy a plan config plans on: built from its input file, or from a nadir capture of the
/// config's built-in scene (generated here) for proxy.source nadir_capture.
proxy::Proxy build_plan_proxy(const ConfigNode& root, const proxy::ProxyOptions& options);

/// The config's top-level `seed` (1 where it has none).
std::uint64_t plan_seed(const ConfigNode& root);

/// Sections `sampling`, `engine`, `heuristic` and `backend` of `root`, on `proxy` as built with
/// `proxy_options`.
std::unique_ptr<EngineSession> make_plan_engine(const ConfigNode& root, const PluginRegistry& registry,
                                                const proxy::Proxy& proxy, const proxy::ProxyOptions& proxy_options,
                                                const Camera& camera);

}  // namespace reconplan
