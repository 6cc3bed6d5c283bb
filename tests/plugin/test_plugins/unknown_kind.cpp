// A plugin whose manifest names a kind reconplan does not have: refused before schema or factory
// (both of which would abort the test if called).
#include <cstdlib>

#include "reconplan/plugin/plugin.h"

namespace {
reconplan::ParameterSchema no_schema() { std::abort(); }
void* no_factory(const reconplan::ParameterSet&) { std::abort(); }
}  // namespace

extern "C" BOOST_SYMBOL_EXPORT const reconplan::PluginManifest* reconplan_plugin_entry() {
  static const reconplan::PluginManifest manifest{reconplan::kPluginAbiVersion, "renderer", "unknown_kind",
                                                  "claims a kind that does not exist", &no_schema, &no_factory};
  return &manifest;
}
