#include <gtest/gtest.h>

#include "reconplan/plugin/plugin.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

TEST(PluginKind, NamesRoundTrip) {
  for (PluginKind kind : {PluginKind::Heuristic, PluginKind::Backend, PluginKind::Optimizer, PluginKind::Tour}) {
    EXPECT_EQ(plugin_kind_from_name(plugin_kind_name(kind)), kind);
  }
  EXPECT_STREQ(plugin_kind_name(PluginKind::Tour), "tour");
  EXPECT_STREQ(plugin_kind_name(PluginKind::Heuristic), "heuristic");
}

TEST(PluginKind, UnknownNameListsTheKinds) {
  try {
    plugin_kind_from_name("heuristics");
    FAIL() << "no error";
  } catch (const PluginError& e) {
    EXPECT_STREQ(e.what(), "unknown plugin kind 'heuristics' (valid kinds: heuristic, backend, optimizer, tour)");
  }
}

}  // namespace
}  // namespace reconplan
