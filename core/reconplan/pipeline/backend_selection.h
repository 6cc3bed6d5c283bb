#pragma once
// The `backend` section, with `auto`: the cuda backend where a usable device exists, else the cpu
// backend with a warning. Any other value names the plugin exactly; there is no silent fallback.
#include <memory>

#include "reconplan/config/config_node.h"
#include "reconplan/engine/backend.h"
#include "reconplan/plugin/plugin_registry.h"

namespace reconplan {

std::shared_ptr<Backend> select_backend(const PluginRegistry& registry, const ConfigNode& section);

}  // namespace reconplan
