// A plugin that needs a symbol no library provides: loading must fail with the loader's message
// ("undefined symbol: ...") instead of crashing at the first call.
#include "reconplan/plugin/plugin.h"

extern "C" int reconplan_test_symbol_nobody_defines();

extern "C" BOOST_SYMBOL_EXPORT const reconplan::PluginManifest* reconplan_plugin_entry() {
  static const int unused = reconplan_test_symbol_nobody_defines();
  (void)unused;
  return nullptr;
}
