// Binding config sections to parameter schemas: every error kind names file:line:column of the
// offending key or value, the owner, and how to fix it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "reconplan/config/parameters.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

ParameterSchema example_schema() {
  ParameterSchema s;
  s.integer("max_iterations", 100).range(1, 10000).describe("iterations of the simplex");
  s.real("step_m", 2.5).min(0.1).with_unit("m").describe("initial simplex size");
  s.boolean("verbose", false).describe("log every iteration");
  s.text("planner", "RRTConnect").one_of({"RRTConnect", "PRMstar"}).describe("OMPL planner");
  s.real_list("weights", {1.0, 2.0}).range(0, 10).describe("per-term weights");
  return s;
}

// Parses `yaml` as file "sec.yaml" and binds its top-level map against the example schema.
ParameterSet bind(const std::string& yaml, const ParameterSchema& schema = example_schema()) {
  return bind_parameters(schema, parse_yaml_string(yaml, "sec.yaml"), "optimizer 'simplex'");
}

std::string bind_error(const std::string& yaml, const ParameterSchema& schema = example_schema()) {
  try {
    bind(yaml, schema);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "binding succeeded for:\n" << yaml;
  return {};
}

TEST(Parameters, DefaultsAndGivenValues) {
  const ParameterSet p = bind("max_iterations: 7\nplanner: PRMstar\nweights: [0.5, 3]\n");
  EXPECT_EQ(p.get_int("max_iterations"), 7);
  EXPECT_DOUBLE_EQ(p.get_real("step_m"), 2.5);
  EXPECT_FALSE(p.get_bool("verbose"));
  EXPECT_EQ(p.get_string("planner"), "PRMstar");
  EXPECT_EQ(p.get_real_list("weights"), (std::vector<double>{0.5, 3.0}));
  EXPECT_TRUE(p.was_given("max_iterations"));
  EXPECT_FALSE(p.was_given("step_m"));
  EXPECT_EQ(p.location("max_iterations").str(), "sec.yaml:1:17");
  EXPECT_EQ(p.location("step_m").str(), "<default>");
  EXPECT_EQ(p.owner(), "optimizer 'simplex'");
}

TEST(Parameters, IntegerAcceptedAsReal) {
  EXPECT_DOUBLE_EQ(bind("step_m: 3\n").get_real("step_m"), 3.0);
  EXPECT_DOUBLE_EQ(bind("step_m: 1e1\n").get_real("step_m"), 10.0);
}

TEST(Parameters, NullNodeGivesAllDefaults) {
  const ParameterSet p = bind_parameters(example_schema(), ConfigNode(), "x");
  EXPECT_EQ(p.get_int("max_iterations"), 100);
  const ParameterSet d = default_parameters(example_schema(), "x");
  EXPECT_EQ(d.get_string("planner"), "RRTConnect");
}

TEST(Parameters, UnknownKeyNamesKeyLocationAndSuggestsNearest) {
  EXPECT_EQ(bind_error("step_m: 1\n  \nmax_iteration: 5\n"),
            "sec.yaml:3:1: optimizer 'simplex': unknown parameter 'max_iteration' (did you mean 'max_iterations'?)");
}

TEST(Parameters, UnknownKeyWithoutNearMatchListsValidKeys) {
  EXPECT_EQ(bind_error("foo: 1\n"),
            "sec.yaml:1:1: optimizer 'simplex': unknown parameter 'foo' (valid parameters: max_iterations, step_m, "
            "verbose, planner, weights)");
  EXPECT_EQ(bind_error("foo: 1\n", ParameterSchema{}),
            "sec.yaml:1:1: optimizer 'simplex': unknown parameter 'foo' (it takes no parameters; remove the key)");
}

TEST(Parameters, IgnoredKeysAreSkipped) {
  const ConfigNode node = parse_yaml_string("plugin: simplex\nstep_m: 4\n", "sec.yaml");
  EXPECT_DOUBLE_EQ(bind_parameters(example_schema(), node, "o", {"plugin"}).get_real("step_m"), 4.0);
  EXPECT_THROW(bind_parameters(example_schema(), node, "o"), ConfigError);
}

TEST(Parameters, MissingRequiredNamesTheSection) {
  ParameterSchema s;
  s.required("target_gsd_m", ParamType::Real).describe("ground sample distance");
  const ConfigNode root = parse_yaml_string("heuristic:\n  plugin: x\n  other: 1\n", "sec.yaml");
  try {
    bind_parameters(s, root.at("heuristic"), "heuristic 'x'", {"plugin", "other"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "sec.yaml:2:3: heuristic 'x': missing required parameter 'target_gsd_m' (add `target_gsd_m: "
                 "<real>`: ground sample distance)");
  }
  EXPECT_THROW(default_parameters(s, "heuristic 'x'"), ConfigError);
}

TEST(Parameters, WrongTypeNamesValueLocation) {
  EXPECT_EQ(bind_error("max_iterations: 2.5\n"),
            "sec.yaml:1:17: optimizer 'simplex': parameter 'max_iterations': an integer expected, got '2.5' "
            "(write a whole number, e.g. max_iterations: 10)");
  EXPECT_EQ(bind_error("verbose: maybe\n"),
            "sec.yaml:1:10: optimizer 'simplex': parameter 'verbose': true or false expected, got 'maybe' "
            "(write verbose: true or verbose: false)");
  EXPECT_EQ(bind_error("step_m: far\n"),
            "sec.yaml:1:9: optimizer 'simplex': parameter 'step_m': a number expected, got 'far' "
            "(write e.g. step_m: 2.5)");
  EXPECT_EQ(bind_error("step_m: \"3\"\n"),
            "sec.yaml:1:9: optimizer 'simplex': parameter 'step_m': a number expected, got '3' "
            "(write e.g. step_m: 2.5)");
  EXPECT_EQ(bind_error("planner: [a, b]\n"),
            "sec.yaml:1:10: optimizer 'simplex': parameter 'planner': a text value expected, got a list "
            "(write e.g. planner: RRTConnect)");
  EXPECT_EQ(bind_error("weights: 3\n"),
            "sec.yaml:1:10: optimizer 'simplex': parameter 'weights': a list of numbers expected, got '3' "
            "(write e.g. weights: [1.0, 2.0])");
  EXPECT_EQ(bind_error("weights: [1, x]\n"),
            "sec.yaml:1:14: optimizer 'simplex': parameter 'weights': a number expected, got 'x' "
            "(write e.g. weights: 2.5)");
}

TEST(Parameters, MissingValue) {
  EXPECT_EQ(bind_error("step_m:\n"),
            "sec.yaml:1:1: optimizer 'simplex': parameter 'step_m': no value given "
            "(give a value or remove the key to use the default 2.5)");
}

TEST(Parameters, OutOfRange) {
  EXPECT_EQ(bind_error("\nmax_iterations: 0\n"),
            "sec.yaml:2:17: optimizer 'simplex': parameter 'max_iterations': 0 is out of range [1, 10000] "
            "(use a value in [1, 10000])");
  EXPECT_EQ(bind_error("step_m: 0.01\n"),
            "sec.yaml:1:9: optimizer 'simplex': parameter 'step_m': 0.01 is out of range >= 0.1 "
            "(use a value >= 0.1 m)");
  EXPECT_EQ(bind_error("weights: [1, 11]\n"),
            "sec.yaml:1:14: optimizer 'simplex': parameter 'weights': 11 is out of range [0, 10] "
            "(use a value in [0, 10])");
  EXPECT_EQ(bind_error("step_m: .nan\n"),
            "sec.yaml:1:9: optimizer 'simplex': parameter 'step_m': NaN is not a valid value (give a number)");
  // The bounds are inclusive.
  EXPECT_EQ(bind("max_iterations: 10000\n").get_int("max_iterations"), 10000);
}

TEST(Parameters, NotAmongChoices) {
  EXPECT_EQ(bind_error("planner: RRTconect\n"),
            "sec.yaml:1:10: optimizer 'simplex': parameter 'planner': 'RRTconect' is not one of RRTConnect, PRMstar "
            "(did you mean 'RRTConnect'?)");
  EXPECT_EQ(bind_error("planner: LazyPRM\n"),
            "sec.yaml:1:10: optimizer 'simplex': parameter 'planner': 'LazyPRM' is not one of RRTConnect, PRMstar "
            "(use one of RRTConnect, PRMstar)");
}

TEST(Parameters, SectionMustBeAMap) {
  EXPECT_EQ(bind_error("[1, 2]\n"),
            "sec.yaml:1:1: optimizer 'simplex': a map of parameters expected, got a list "
            "(write one `name: value` per line below the section)");
}

TEST(Parameters, FailNamesTheParameterLocation) {
  const ParameterSet p = bind("step_m: 4\n");
  try {
    p.fail("step_m", "must be smaller than max_distance_m");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "sec.yaml:1:9: optimizer 'simplex': must be smaller than max_distance_m");
  }
}

TEST(Parameters, GettersRejectProgrammingErrors) {
  const ParameterSet p = bind("");
  EXPECT_THROW(p.get_real("max_iterations"), Error);
  EXPECT_THROW(p.get_int("no_such"), Error);
  ParameterSchema s;
  s.real("a", 1);
  EXPECT_THROW(s.real("a", 2), Error);
}

TEST(Parameters, ToJson) {
  const nlohmann::json j = bind("verbose: yes\n").to_json();
  EXPECT_EQ(j["max_iterations"], 100);
  EXPECT_EQ(j["step_m"], 2.5);
  EXPECT_EQ(j["verbose"], true);
  EXPECT_EQ(j["planner"], "RRTConnect");
  EXPECT_EQ(j["weights"], nlohmann::json::array({1.0, 2.0}));
}

TEST(Parameters, NearestMatch) {
  EXPECT_EQ(nearest_match("max_iteration", {"step_m", "max_iterations"}), "max_iterations");
  EXPECT_EQ(nearest_match("smit2018", {"smith2018", "furukawa2010"}), "smith2018");
  EXPECT_EQ(nearest_match("Simplex", {"simplex"}), "simplex");
  EXPECT_EQ(nearest_match("zzz", {"simplex", "two_opt"}), "");
  EXPECT_EQ(nearest_match("a", {}), "");
}

}  // namespace
}  // namespace reconplan
