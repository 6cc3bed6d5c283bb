// The plugin loader against deliberately broken plugins (tests/plugin/test_plugins): each defect is
// refused with a message that names the file, what is wrong and how to fix it; good plugins load,
// bind their parameters and stay loaded while their objects live.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "reconplan/plugin/plugin_registry.h"
#include "reconplan/tour/tour_solver.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = RECONPLAN_TEST_PLUGIN_DIR;

fs::path plugin_file(const std::string& stem) { return kDir / (stem + ".so"); }

std::string inspect_error(const fs::path& library) {
  try {
    inspect_plugin_library(library);
  } catch (const PluginError& e) {
    return e.what();
  }
  ADD_FAILURE() << "loaded " << library;
  return {};
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

bool is_loaded(const fs::path& library) {
  void* handle = ::dlopen(library.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (handle) ::dlclose(handle);
  return handle != nullptr;
}

TEST(PluginLoader, GoodPluginManifest) {
  const PluginInfo info = inspect_plugin_library(plugin_file("reconplan_tour_good"));
  EXPECT_EQ(info.kind, PluginKind::Tour);
  EXPECT_EQ(info.name, "good");
  EXPECT_EQ(info.summary, "visits the stops in index order (test plugin)");
  EXPECT_EQ(info.library, plugin_file("reconplan_tour_good"));
  ASSERT_EQ(info.schema.specs().size(), 3u);
  EXPECT_EQ(info.schema.specs()[0].name, "reverse");
  // Inspecting does not keep the library loaded.
  EXPECT_FALSE(is_loaded(plugin_file("reconplan_tour_good")));
}

TEST(PluginLoader, WrongAbiVersion) {
  const fs::path file = plugin_file("reconplan_tour_wrong_abi");
  EXPECT_EQ(inspect_error(file), file.string() + ": ABI version 999, expected " + std::to_string(kPluginAbiVersion) +
                                     " (rebuild the plugin against this version of reconplan)");
}

TEST(PluginLoader, UnknownKind) {
  const fs::path file = plugin_file("reconplan_tour_unknown_kind");
  EXPECT_EQ(inspect_error(file),
            file.string() + ": unknown kind 'renderer' (a plugin implements one of heuristic, backend, optimizer, "
                            "tour; use RECONPLAN_EXPORT_PLUGIN(...))");
}

TEST(PluginLoader, KindDiffersFromFileName) {
  const fs::path file = plugin_file("reconplan_optimizer_good");
  EXPECT_EQ(inspect_error(file),
            file.string() + ": the file name does not match the plugin's kind and name (tour 'good') (name the "
                            "library reconplan_tour_good.so, as reconplan_add_plugin(KIND tour NAME good) does)");
}

TEST(PluginLoader, MissingEntryPoint) {
  const fs::path file = plugin_file("reconplan_tour_no_entry");
  EXPECT_EQ(inspect_error(file), file.string() + ": missing entry point 'reconplan_plugin_entry' (end the plugin's "
                                                 "main file with RECONPLAN_EXPORT_PLUGIN(...))");
}

TEST(PluginLoader, LibraryThatFailsToLoadGivesTheLoadersMessage) {
  const fs::path file = plugin_file("reconplan_tour_unresolved");
  const std::string message = inspect_error(file);
  EXPECT_TRUE(contains(message, file.string() + ": the library fails to load: ")) << message;
  EXPECT_TRUE(contains(message, "undefined symbol: reconplan_test_symbol_nobody_defines")) << message;
  EXPECT_TRUE(contains(message, "(rebuild it against this reconplan and check its dependencies with: ldd " +
                                    file.string() + ")"))
      << message;
}

TEST(PluginLoader, NotALibrary) {
  const fs::path dir = fs::path(::testing::TempDir()) / "reconplan_not_a_library";
  fs::create_directories(dir);
  const fs::path file = dir / "reconplan_tour_text.so";
  std::ofstream(file) << "this is not an ELF file\n";
  const std::string message = inspect_error(file);
  EXPECT_TRUE(contains(message, file.string() + ": the library fails to load: ")) << message;
  EXPECT_TRUE(contains(message, "file too short") || contains(message, "invalid ELF header")) << message;
  fs::remove_all(dir);
}

class Registry : public ::testing::Test {
 protected:
  void SetUp() override { ::unsetenv("RECONPLAN_PLUGIN_PATH"); }
  void TearDown() override { ::unsetenv("RECONPLAN_PLUGIN_PATH"); }
};

TEST_F(Registry, DiscoversGoodPluginsAndReportsEveryBrokenOne) {
  const PluginRegistry registry = PluginRegistry::discover({kDir});
  // (The build tree's real plugins may be found too: only the test plugins are checked.)
  ASSERT_NE(registry.find(PluginKind::Tour, "good"), nullptr);
  EXPECT_EQ(registry.find(PluginKind::Optimizer, "good"), nullptr);
  EXPECT_EQ(registry.searched().front(), kDir);
  // The build tree's plugin directory is searched last.
  EXPECT_EQ(registry.searched().back(), default_plugin_directory());
  std::string problems;
  for (const auto& p : registry.problems()) problems += p + "\n";
  for (const char* broken : {"reconplan_optimizer_good", "reconplan_tour_wrong_abi", "reconplan_tour_unknown_kind",
                             "reconplan_tour_no_entry", "reconplan_tour_unresolved"}) {
    EXPECT_TRUE(contains(problems, plugin_file(broken).string() + ": ")) << broken << " not in\n" << problems;
  }
}

TEST_F(Registry, DefaultDirectoryIsNextToTheCoreLibrary) {
  EXPECT_EQ(fs::weakly_canonical(default_plugin_directory()),
            fs::weakly_canonical(fs::path(RECONPLAN_BINARY_DIR) / "lib" / "reconplan" / "plugins"));
}

TEST_F(Registry, UnknownPluginNamesAvailableNearestAndSearched) {
  const PluginRegistry registry = PluginRegistry::discover({kDir});
  try {
    registry.get(PluginKind::Tour, "god");
    FAIL() << "no error";
  } catch (const PluginError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("unknown tour plugin 'god' (did you mean 'good'? available: ", 0), 0u) << message;
    EXPECT_TRUE(contains(message, "good")) << message;
    EXPECT_TRUE(contains(message, "; searched: " + kDir.string() + ", ")) << message;
    EXPECT_TRUE(contains(message, default_plugin_directory().string())) << message;
  }
  try {
    PluginRegistry().get(PluginKind::Heuristic, "smith2018");
    FAIL() << "no error";
  } catch (const PluginError& e) {
    EXPECT_STREQ(e.what(),
                 "unknown heuristic plugin 'smith2018' (no heuristic plugins were found; searched: nothing)");
  }
}

TEST_F(Registry, SearchOrderConfigThenEnvironmentThenTree) {
  // A copy of the good plugin in another directory: the first path searched wins.
  const fs::path copy_dir = fs::path(::testing::TempDir()) / "reconplan_plugin_copy";
  fs::remove_all(copy_dir);
  fs::create_directories(copy_dir);
  fs::copy_file(plugin_file("reconplan_tour_good"), copy_dir / "reconplan_tour_good.so");

  ::setenv("RECONPLAN_PLUGIN_PATH", (kDir.string() + "::/nonexistent/reconplan").c_str(), 1);
  const PluginRegistry from_config = PluginRegistry::discover({copy_dir});
  ASSERT_NE(from_config.find(PluginKind::Tour, "good"), nullptr);
  EXPECT_EQ(from_config.find(PluginKind::Tour, "good")->library, copy_dir / "reconplan_tour_good.so");
  ASSERT_GE(from_config.searched().size(), 3u);
  EXPECT_EQ(from_config.searched()[0], copy_dir);
  EXPECT_EQ(from_config.searched()[1], kDir);
  EXPECT_EQ(from_config.searched()[2], fs::path("/nonexistent/reconplan"));
  std::string problems;
  for (const auto& p : from_config.problems()) problems += p + "\n";
  EXPECT_TRUE(contains(problems, plugin_file("reconplan_tour_good").string() + ": tour 'good' ignored, already found in " +
                                     (copy_dir / "reconplan_tour_good.so").string()))
      << problems;
  EXPECT_TRUE(contains(problems, "/nonexistent/reconplan: plugin path from RECONPLAN_PLUGIN_PATH does not exist"))
      << problems;

  const PluginRegistry from_env = PluginRegistry::discover();
  ASSERT_NE(from_env.find(PluginKind::Tour, "good"), nullptr);
  EXPECT_EQ(from_env.find(PluginKind::Tour, "good")->library, plugin_file("reconplan_tour_good"));
  fs::remove_all(copy_dir);
}

TEST_F(Registry, CreatesFromConfigAndKeepsTheLibraryLoaded) {
  const fs::path file = plugin_file("reconplan_tour_good");
  std::shared_ptr<TourSolver> solver;
  {
    const PluginRegistry registry = PluginRegistry::discover({kDir});
    const ConfigNode root = parse_yaml_string("tour:\n  plugin: good\n  reverse: true\n", "t.yaml");
    solver = registry.create_from_config<TourSolver>(root.at("tour"), "tour");
  }
  // The registry is gone; the object still works because it holds its library.
  ASSERT_TRUE(is_loaded(file));
  TourProblem problem;
  problem.stops = {Vec3d(1, 0, 0), Vec3d(2, 0, 0), Vec3d(3, 0, 0)};
  solver->setup(problem);
  const TourResult result = solver->solve(Termination());
  EXPECT_EQ(result.order, (std::vector<std::uint32_t>{2, 1, 0}));
  EXPECT_DOUBLE_EQ(result.length_m, 6.0);
  solver.reset();
  EXPECT_FALSE(is_loaded(file));
}

TEST_F(Registry, BindSectionScalarShorthandAndMap) {
  const PluginRegistry registry = PluginRegistry::discover({kDir});
  const ConfigNode root = parse_yaml_string("a: good\nb: {plugin: good, min_stops: 4}\n", "t.yaml");
  const auto [name_a, params_a] = registry.bind_section(PluginKind::Tour, root.at("a"), "tour");
  EXPECT_EQ(name_a, "good");
  EXPECT_EQ(params_a.get_int("min_stops"), 0);
  EXPECT_EQ(params_a.owner(), "tour 'good'");
  const auto [name_b, params_b] = registry.bind_section(PluginKind::Tour, root.at("b"), "tour");
  EXPECT_EQ(params_b.get_int("min_stops"), 4);
  EXPECT_EQ(params_b.location("min_stops").str(), "t.yaml:2:30");
}

TEST_F(Registry, BindSectionErrorsHaveLocations) {
  const PluginRegistry registry = PluginRegistry::discover({kDir});
  const ConfigNode root = parse_yaml_string(
      "unknown_key:\n  plugin: good\n  min_stop: 1\n"
      "no_plugin:\n  min_stops: 1\n"
      "bad_name: gooood\n"
      "empty:\n"
      "bad_value: {plugin: good, max_stops: 5000}\n",
      "t.yaml");
  const auto error = [&](const std::string& key) -> std::string {
    try {
      registry.bind_section(PluginKind::Tour, root.at(key), "tour");
    } catch (const Error& e) {
      return e.what();
    }
    ADD_FAILURE() << key << ": no error";
    return {};
  };
  EXPECT_EQ(error("unknown_key"), "t.yaml:3:3: tour 'good': unknown parameter 'min_stop' (did you mean 'min_stops'?)");
  EXPECT_EQ(error("no_plugin"), "t.yaml:5:3: tour: missing key 'plugin' (name the tour plugin: `plugin: good`)");
  EXPECT_TRUE(contains(error("bad_name"), "t.yaml:6:11: tour: unknown tour plugin 'gooood' (did you mean 'good'?"))
      << error("bad_name");
  EXPECT_EQ(error("empty"), "t.yaml:7:1: tour: no tour plugin configured (write `tour: good` or a map with `plugin:`)");
  EXPECT_EQ(error("bad_value"),
            "t.yaml:8:38: tour 'good': parameter 'max_stops': 5000 is out of range [0, 1000] (use a value in [0, 1000])");
}

TEST_F(Registry, ConstructorErrorsReachTheCaller) {
  const PluginRegistry registry = PluginRegistry::discover({kDir});
  const ConfigNode root = parse_yaml_string("tour: {plugin: good, min_stops: 5, max_stops: 2}\n", "t.yaml");
  try {
    registry.create_from_config<TourSolver>(root.at("tour"), "tour");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "t.yaml:1:47: tour 'good': max_stops must be >= min_stops");
  }
}

// The registry (and with it the plugin library) is often destroyed while an error thrown by a
// plugin unwinds to the handler that prints it: the error must not live in the unloaded library.
TEST_F(Registry, ErrorsThrownByAPluginOutliveItsLibrary) {
  std::exception_ptr caught;
  {
    const PluginRegistry registry = PluginRegistry::discover({kDir});
    const ConfigNode root = parse_yaml_string("tour: {plugin: good, min_stops: 5, max_stops: 2}\n", "t.yaml");
    try {
      registry.create_from_config<TourSolver>(root.at("tour"), "tour");
    } catch (...) {
      caught = std::current_exception();
    }
  }
  ASSERT_TRUE(caught);
  try {
    std::rethrow_exception(caught);
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "t.yaml:1:47: tour 'good': max_stops must be >= min_stops");
  }
  caught = nullptr;  // destroys the exception object: its destructor is in the core library
}

TEST(PluginSearchPaths, FromConfigRelativeToTheFile) {
  const fs::path dir = fs::path(::testing::TempDir()) / "reconplan_search_paths";
  fs::create_directories(dir);
  const fs::path file = dir / "c.yaml";
  std::ofstream(file) << "plugins:\n  paths: [my_plugins, /abs/dir]\n";
  const ConfigNode config = load_config(file, {"plugins.paths=[rel]"});
  EXPECT_EQ(plugin_search_paths(config), std::vector<fs::path>{"rel"});
  const ConfigNode from_file = load_config(file);
  EXPECT_EQ(plugin_search_paths(from_file), (std::vector<fs::path>{dir / "my_plugins", "/abs/dir"}));
  EXPECT_TRUE(plugin_search_paths(default_config()).empty());
  fs::remove_all(dir);
}

TEST(PluginSearchPaths, RejectsUnknownKeys) {
  const ConfigNode config = parse_yaml_string("plugins:\n  path: [x]\n", "c.yaml");
  try {
    plugin_search_paths(config);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "c.yaml:2:3: plugins: unknown key 'path' (did you mean 'paths'?)");
  }
}

}  // namespace
}  // namespace reconplan
