// The plugin boundary (issue 20): whatever a plugin throws, from its schema, its constructor or
// a call, becomes one reconplan error naming the plugin; a library that fails to load is named,
// with the reason, when a config asks for the plugin it should provide.
#include <gtest/gtest.h>

#include <stdexcept>

#include "reconplan/plugin/plugin_registry.h"
#include "reconplan/tour/tour_solver.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = RECONPLAN_TEST_PLUGIN_DIR;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

ConfigNode throwing_section(const std::string& where) {
  return parse_yaml_string("tour:\n  plugin: throwing\n  throw_in: " + where + "\n", "c.yaml").at("tour");
}

TEST(PluginBoundary, NonStandardExceptionFromTheConstructorNamesThePlugin) {
  const PluginRegistry registry = PluginRegistry::discover({kDir / "reconplan_tour_throwing.so"});
  try {
    registry.create_from_config<TourSolver>(throwing_section("construct"), "tour");
    FAIL() << "nothing thrown";
  } catch (const PluginFailure& e) {
    EXPECT_TRUE(contains(e.what(), "tour 'throwing'")) << e.what();
    EXPECT_TRUE(contains(e.what(), "not a std::exception")) << e.what();
  }
}

TEST(PluginBoundary, CallPluginTurnsEveryExceptionTypeIntoAnErrorNamingThePlugin) {
  const PluginRegistry registry = PluginRegistry::discover({kDir / "reconplan_tour_throwing.so"});
  for (const std::string where : {"setup", "solve"}) {
    SCOPED_TRACE(where);
    auto solver = registry.create_from_config<TourSolver>(throwing_section(where), "tour");
    try {
      call_plugin("tour 'throwing'", [&] {
        solver->setup(TourProblem{});
        return solver->solve(Termination());
      });
      FAIL() << "nothing thrown";
    } catch (const PluginFailure& e) {
      EXPECT_TRUE(contains(e.what(), "tour 'throwing' threw an exception that is not a std::exception")) << e.what();
    }
  }
  // std::exceptions keep their message; reconplan errors pass unchanged.
  try {
    call_plugin("x", [] { throw std::out_of_range("index 7"); });
  } catch (const PluginFailure& e) {
    EXPECT_TRUE(contains(e.what(), "x failed: index 7")) << e.what();
  }
  EXPECT_THROW(call_plugin("x", [] { throw ConfigError("c.yaml:1:1: bad"); }), ConfigError);
}

TEST(PluginBoundary, SchemaThatThrowsAnIntIsADiscoveryProblemAndTheReasonOfTheMissingPlugin) {
  const PluginRegistry registry = PluginRegistry::discover({kDir / "reconplan_tour_schema_throws.so"});
  ASSERT_FALSE(registry.problems().empty());
  EXPECT_TRUE(contains(registry.problems().front(), "schema() threw")) << registry.problems().front();
  try {
    registry.get(PluginKind::Tour, "schema_throws");
    FAIL() << "found";
  } catch (const PluginError& e) {
    EXPECT_TRUE(contains(e.what(), "tour plugin 'schema_throws' is not available")) << e.what();
    EXPECT_TRUE(contains(e.what(), "reconplan_tour_schema_throws.so")) << e.what();
  }
}

TEST(PluginBoundary, UnknownPluginErrorNamesLibrariesThatFailedToLoad) {
  // libm is a real library but no plugin: asked for a plugin the config names, the error says so.
  const PluginRegistry registry = PluginRegistry::discover({"/lib/x86_64-linux-gnu/libm.so.6"});
  try {
    registry.get(PluginKind::Optimizer, "ghost");
    FAIL() << "found";
  } catch (const PluginError& e) {
    EXPECT_TRUE(contains(e.what(), "libm.so.6")) << e.what();
    EXPECT_TRUE(contains(e.what(), "missing entry point")) << e.what();
  }
}

}  // namespace
}  // namespace reconplan
