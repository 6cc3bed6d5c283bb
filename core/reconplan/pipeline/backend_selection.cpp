#include "reconplan/pipeline/backend_selection.h"

#include <spdlog/spdlog.h>

#include "reconplan/util/error.h"

namespace reconplan {

std::shared_ptr<Backend> select_backend(const PluginRegistry& registry, const ConfigNode& section) {
  if (!(section.is_scalar() && section.text() == "auto")) {
    return registry.create_from_config<Backend>(section, "backend");
  }
  if (registry.find(PluginKind::Backend, "cuda") == nullptr) {
    spdlog::warn("backend: auto: the cuda backend is not installed (built without nvcc); using cpu");
  } else {
    try {
      // The cuda backend checks for a usable device when it is constructed.
      return registry.create<Backend>("cuda", default_parameters(registry.get(PluginKind::Backend, "cuda").schema,
                                                                 "backend 'cuda'"));
    } catch (const DeviceError& e) {
      spdlog::warn("backend: auto: no usable CUDA device ({}); using cpu", e.what());
    }
  }
  return registry.create<Backend>("cpu", default_parameters(registry.get(PluginKind::Backend, "cpu").schema,
                                                            "backend 'cpu'"));
}

}  // namespace reconplan
