#include "reconplan/plugin/plugin.h"

#include "reconplan/util/error.h"

namespace reconplan {

namespace {
constexpr PluginKind kAllKinds[] = {PluginKind::Heuristic, PluginKind::Backend, PluginKind::Optimizer,
                                    PluginKind::Tour};
}

const char* plugin_kind_name(PluginKind kind) {
  switch (kind) {
    case PluginKind::Heuristic: return "heuristic";
    case PluginKind::Backend: return "backend";
    case PluginKind::Optimizer: return "optimizer";
    case PluginKind::Tour: return "tour";
  }
  return "unknown";
}

PluginKind plugin_kind_from_name(const std::string& name) {
  for (PluginKind kind : kAllKinds) {
    if (name == plugin_kind_name(kind)) return kind;
  }
  throw PluginError("unknown plugin kind '" + name + "' (valid kinds: heuristic, backend, optimizer, tour)");
}

}  // namespace reconplan
