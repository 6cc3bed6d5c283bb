// ConfigNode: YAML parsing with locations, `base:` inheritance, `--set` overrides, merging and
// JSON/YAML output.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "reconplan/config/config_node.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class ConfigFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / ("reconplan_config_" + std::string(info->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path;
  }
  fs::path dir_;
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return {};
}

TEST(ConfigNode, ParsesWithOneBasedLocations) {
  const ConfigNode root = parse_yaml_string("seed: 3\nengine:\n  h_max: 2.5\n  list: [1, 2]\n", "a.yaml");
  ASSERT_TRUE(root.is_map());
  EXPECT_EQ(root.keys(), (std::vector<std::string>{"seed", "engine"}));
  EXPECT_EQ(root.at("seed").as_int(), 3);
  EXPECT_EQ(root.at("seed").location().str(), "a.yaml:1:7");
  EXPECT_EQ(root.key_location("engine").str(), "a.yaml:2:1");
  const ConfigNode& h = root.at("engine").at("h_max");
  EXPECT_DOUBLE_EQ(h.as_double(), 2.5);
  EXPECT_EQ(h.location().str(), "a.yaml:3:10");
  EXPECT_EQ(root.at("engine").key_location("h_max").str(), "a.yaml:3:3");
  EXPECT_EQ(root.at("engine").at("list").items().at(1).location().str(), "a.yaml:4:13");
}

TEST(ConfigNode, TypedAccessorsReportLocation) {
  const ConfigNode root = parse_yaml_string("a: x\nb: [1]\nc: \"1\"\nd: yes\n", "a.yaml");
  EXPECT_EQ(error_of([&] { root.at("a").as_double(); }), "a.yaml:1:4: number expected, got 'x'");
  EXPECT_EQ(error_of([&] { root.at("b").as_int(); }), "a.yaml:2:4: integer expected, got a list");
  EXPECT_EQ(error_of([&] { root.at("c").as_int(); }), "a.yaml:3:4: integer expected, got '1'");
  EXPECT_EQ(error_of([&] { root.at("a").as_bool(); }), "a.yaml:1:4: true or false expected, got 'x'");
  EXPECT_EQ(error_of([&] { root.at("b").text(); }), "a.yaml:2:4: a single value expected, got a list");
  EXPECT_EQ(error_of([&] { root.at("zzz"); }), "a.yaml:1:1: missing key 'zzz'");
  EXPECT_TRUE(root.at("d").as_bool());
  EXPECT_TRUE(root.at("c").is_quoted());
}

TEST(ConfigNode, SyntaxErrorsAndDuplicateKeysHaveLocations) {
  EXPECT_EQ(error_of([] { parse_yaml_string("a: 1\nb: [1, 2\n", "bad.yaml"); }).rfind("bad.yaml:", 0), 0u);
  EXPECT_NE(error_of([] { parse_yaml_string("a: 1\nb: [1, 2\n", "bad.yaml"); }).find("YAML syntax error"),
            std::string::npos);
  EXPECT_EQ(error_of([] { parse_yaml_string("a: 1\nb: 2\na: 3\n", "dup.yaml"); }),
            "dup.yaml:3:1: config: duplicate key 'a', first given at dup.yaml:1:1 (remove one of them)");
}

TEST(ConfigNode, ToJsonConvertsPlainScalars) {
  const ConfigNode root =
      parse_yaml_string("i: 3\nr: 2.5\nb: true\ns: town-small\nq: \"12\"\nn: ~\nl: [1, x]\nm: {}\n", "a.yaml");
  const nlohmann::json expected = {{"i", 3},        {"r", 2.5},     {"b", true},
                                   {"s", "town-small"}, {"q", "12"}, {"n", nullptr},
                                   {"l", {1, "x"}}, {"m", nlohmann::json::object()}};
  EXPECT_EQ(root.to_json(), expected);
}

TEST(ConfigNode, ToYamlRoundTrips) {
  const ConfigNode root = parse_yaml_string(
      "seed: 1\nname: \"007\"\nempty: ~\nnested:\n  list: [1.5, 2]\n  deep: {a: b}\n  none: []\n"
      "text: \"a: b # not a comment\"\n",
      "a.yaml");
  const ConfigNode again = parse_yaml_string(root.to_yaml(), "again.yaml");
  EXPECT_EQ(again.to_json(), root.to_json());
  EXPECT_TRUE(again.at("name").is_quoted());
}

TEST_F(ConfigFiles, FileWithoutBaseExtendsTheEmbeddedDefault) {
  const fs::path file = write("a.yaml", "seed: 42\n");
  const ConfigNode config = load_config(file);
  const ConfigNode defaults = default_config();
  EXPECT_EQ(config.at("seed").as_int(), 42);
  EXPECT_EQ(config.at("seed").location().str(), file.string() + ":1:7");
  for (const auto& key : defaults.keys()) {
    EXPECT_TRUE(config.has(key)) << key;
    if (key != "seed") {
      EXPECT_EQ(config.at(key).to_json(), defaults.at(key).to_json()) << key;
    }
  }
}

TEST_F(ConfigFiles, EmbeddedDefaultIsConfigsDefaultYaml) {
  const ConfigNode on_disk = parse_yaml_file(fs::path(RECONPLAN_SOURCE_DIR) / "configs" / "default.yaml");
  EXPECT_EQ(default_config().to_json(), on_disk.to_json());
  EXPECT_EQ(default_config().location().file, "<embedded default.yaml>");
}

TEST_F(ConfigFiles, BaseChainsAreRelativeToTheIncludingFile) {
  write("common/c.yaml", "seed: 1\nscene:\n  seed: 7\nextra_c: c\n");
  write("common/b.yaml", "base: c.yaml\nseed: 2\nextra_b: b\n");
  const fs::path a = write("a.yaml", "base: common/b.yaml\nseed: 3\n");
  const ConfigNode config = load_config(a);
  EXPECT_EQ(config.at("seed").as_int(), 3);
  EXPECT_EQ(config.at("extra_b").as_string(), "b");
  EXPECT_EQ(config.at("extra_c").as_string(), "c");
  EXPECT_EQ(config.at("scene").at("seed").as_int(), 7);
  EXPECT_EQ(config.at("scene").at("seed").location().str(), (dir_ / "common/c.yaml").string() + ":3:9");
  EXPECT_FALSE(config.has("base"));
  // The end of the chain, c.yaml, names no base: it extends the embedded default.
  EXPECT_TRUE(config.has("heuristic"));
  EXPECT_EQ(config.at("scene").at("preset").to_json(), default_config().at("scene").at("preset").to_json());
}

TEST_F(ConfigFiles, BaseDefaultYamlFallsBackToTheEmbeddedDefault) {
  const fs::path a = write("a.yaml", "base: default.yaml\nseed: 9\n");
  const ConfigNode config = load_config(a);
  EXPECT_EQ(config.at("seed").as_int(), 9);
  EXPECT_EQ(config.at("heuristic").to_json(), default_config().at("heuristic").to_json());
}

TEST_F(ConfigFiles, BaseCycleIsAnError) {
  const fs::path a = write("a.yaml", "base: b.yaml\n");
  write("b.yaml", "seed: 1\nbase: a.yaml\n");
  EXPECT_EQ(error_of([&] { load_config(a); }),
            (dir_ / "b.yaml").string() +
                ":2:7: config: base cycle a.yaml -> b.yaml -> a.yaml (remove the base: that closes the loop)");
  const fs::path self = write("self.yaml", "base: ./self.yaml\n");
  EXPECT_NE(error_of([&] { load_config(self); }).find("base cycle self.yaml -> self.yaml"), std::string::npos);
}

TEST_F(ConfigFiles, MissingOrBadBase) {
  const fs::path a = write("a.yaml", "seed: 1\nbase: nowhere.yaml\n");
  EXPECT_EQ(error_of([&] { load_config(a); }),
            (dir_ / "a.yaml").string() + ":2:7: config: base file '" + (dir_ / "nowhere.yaml").string() +
                "' not found (base: paths are relative to the including file)");
  const fs::path b = write("b.yaml", "base: [x.yaml]\n");
  EXPECT_EQ(error_of([&] { load_config(b); }),
            (dir_ / "b.yaml").string() +
                ":1:7: config: base must be the file name of another config, got a list (write `base: other.yaml`)");
}

TEST_F(ConfigFiles, TopLevelMustBeAMapAndFileMustExist) {
  const fs::path list = write("list.yaml", "- a\n- b\n");
  EXPECT_EQ(error_of([&] { load_config(list); }),
            list.string() + ":1:1: config: the top level must be a map of sections (section: ...), got a list");
  EXPECT_NE(error_of([&] { load_config(dir_ / "missing.yaml"); }).find("missing.yaml: config: file not found"),
            std::string::npos);
  // An empty file is an empty config: the defaults.
  EXPECT_EQ(load_config(write("empty.yaml", "")).to_json(), default_config().to_json());
}

TEST(ConfigOverrides, NestedKeyGetsSetLocation) {
  const ConfigNode config = default_config({"engine.h_max=5", "seed=11"});
  EXPECT_DOUBLE_EQ(config.at("engine").at("h_max").as_double(), 5.0);
  EXPECT_EQ(config.at("engine").at("h_max").location().str(), "--set");
  EXPECT_EQ(config.at("seed").as_int(), 11);
  // Siblings are untouched.
  EXPECT_EQ(config.at("engine").at("lambda").to_json(), default_config().at("engine").at("lambda").to_json());
}

TEST(ConfigOverrides, ValuesAreYaml) {
  ConfigNode root = parse_yaml_string("a: 1\n", "a.yaml");
  apply_overrides(root, {"list=[1, 2.5]", "map={x: 1}", "text='5'", "empty="});
  EXPECT_EQ(root.at("list").to_json(), nlohmann::json::array({1, 2.5}));
  EXPECT_EQ(root.at("map").at("x").as_int(), 1);
  EXPECT_EQ(root.at("text").to_json(), "5");
  EXPECT_TRUE(root.at("empty").is_null());
  EXPECT_EQ(root.at("list").items().at(0).location().str(), "--set");
}

TEST(ConfigOverrides, OnAScalarShorthandKeepsThePluginName) {
  ConfigNode root = parse_yaml_string("optimizer: simplex\n", "a.yaml");
  apply_overrides(root, {"optimizer.max_iterations=10"});
  const ConfigNode& optimizer = root.at("optimizer");
  ASSERT_TRUE(optimizer.is_map());
  EXPECT_EQ(optimizer.at("plugin").as_string(), "simplex");
  EXPECT_EQ(optimizer.at("plugin").location().str(), "a.yaml:1:12");
  EXPECT_EQ(optimizer.at("max_iterations").as_int(), 10);
}

TEST(ConfigOverrides, CreatesNewKeys) {
  ConfigNode root = parse_yaml_string("a: 1\n", "a.yaml");
  apply_overrides(root, {"new_section.sub.key=x"});
  EXPECT_EQ(root.at("new_section").at("sub").at("key").as_string(), "x");
  EXPECT_EQ(root.keys(), (std::vector<std::string>{"a", "new_section"}));
}

TEST(ConfigOverrides, ChangingThePluginDropsTheOldPluginsParameters) {
  ConfigNode root = parse_yaml_string("heuristic:\n  plugin: smith2018\n  max_distance_m: 50\n", "a.yaml");
  ConfigNode same = root;
  apply_overrides(root, {"heuristic.plugin=furukawa2010"});
  EXPECT_EQ(root.at("heuristic").to_json(), (nlohmann::json{{"plugin", "furukawa2010"}}));
  apply_overrides(same, {"heuristic.plugin=smith2018"});
  EXPECT_TRUE(same.at("heuristic").has("max_distance_m"));
  apply_overrides(same, {"heuristic=other"});
  EXPECT_EQ(same.at("heuristic").as_string(), "other");
}

TEST(ConfigOverrides, Errors) {
  ConfigNode root = parse_yaml_string("plugins:\n  paths: [a]\n", "a.yaml");
  EXPECT_EQ(error_of([&] { apply_overrides(root, {"seed"}); }),
            "--set: 'seed': expected key=value (e.g. --set optimizer.max_iterations=100)");
  EXPECT_EQ(error_of([&] { apply_overrides(root, {"engine..h=1"}); }),
            "--set: 'engine..h=1': empty key in 'engine..h' (write section.key=value, e.g. --set "
            "optimizer.max_iterations=100)");
  EXPECT_EQ(error_of([&] { apply_overrides(root, {"plugins.paths.x=1"}); }),
            "--set: 'plugins.paths.x=1': 'paths' is a list (set it as a whole, e.g. --set paths=[a, b])");
  EXPECT_NE(error_of([&] { apply_overrides(root, {"a=[1,"}); }).find("the value is not valid YAML"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_overrides(root, {"base=x.yaml"}); }).find("base cannot be overridden"),
            std::string::npos);
}

TEST_F(ConfigFiles, OverridesApplyAfterBases) {
  const fs::path a = write("a.yaml", "sampling:\n  density_per_m2: 4\n");
  const ConfigNode config = load_config(a, {"sampling.density_per_m2=9"});
  EXPECT_EQ(config.at("sampling").at("density_per_m2").as_int(), 9);
}

TEST(ConfigMerge, MapsMergeOtherValuesReplace) {
  ConfigNode base = parse_yaml_string("a: {x: 1, y: [1, 2]}\nb: 1\n", "base.yaml");
  const ConfigNode overlay = parse_yaml_string("a: {y: [3], z: 2}\nb: {plugin: p}\n", "top.yaml");
  merge_config(base, overlay);
  EXPECT_EQ(base.to_json(), (nlohmann::json{{"a", {{"x", 1}, {"y", {3}}, {"z", 2}}}, {"b", {{"plugin", "p"}}}}));
  EXPECT_EQ(base.at("a").at("x").location().file, "base.yaml");
  EXPECT_EQ(base.at("a").at("z").location().file, "top.yaml");
}

TEST(ConfigMerge, NullDisablesASection) {
  ConfigNode base = parse_yaml_string("tour: two_opt\n", "base.yaml");
  merge_config(base, parse_yaml_string("tour: ~\n", "top.yaml"));
  EXPECT_TRUE(base.at("tour").is_null());
}

TEST_F(ConfigFiles, WriteResolvedConfigReadsBackTheSame) {
  const ConfigNode config = default_config({"seed=5", "optimizer.max_iterations=3"});
  const fs::path out = dir_ / "config.yaml";
  write_resolved_config(config, out, "test");
  EXPECT_EQ(load_config(out).to_json(), config.to_json());
  std::ifstream in(out);
  std::string first_line;
  std::getline(in, first_line);
  EXPECT_EQ(first_line, "# Fully resolved reconplan configuration (test).");
  EXPECT_THROW(write_resolved_config(config, dir_ / "no" / "such" / "dir.yaml"), InputError);
}

TEST(ShippedConfigs, EveryConfigInConfigsLoads) {
  int loaded = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(RECONPLAN_SOURCE_DIR) / "configs")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const ConfigNode config = load_config(entry.path());
    EXPECT_TRUE(config.is_map());
    EXPECT_FALSE(config.has("base"));
    ++loaded;
  }
  EXPECT_GE(loaded, 1);
}

}  // namespace
}  // namespace reconplan
