// OptionSchema: one declaration per parameter gives the schema (default from the member's
// initialiser), the binding, the range checks of options built in code and the cross-field rules.
#include <gtest/gtest.h>

#include "reconplan/config/option_schema.h"

namespace reconplan {
namespace {

enum class Mode { Fast, Exact };
struct Inner {
  float weight = 0.25f;
};
struct Example {
  int restarts = 8;
  std::uint64_t budget = 0;
  double lo_m = 1.0, hi_m = 5.0;
  bool verbose = false;
  std::string planner = "RRTConnect";
  Mode mode = Mode::Exact;
  Inner inner;
  double fraction = 0.95;
};

const OptionSchema<Example>& example_schema() {
  static const OptionSchema<Example> schema = [] {
    OptionSchema<Example> s;
    s.field("restarts", &Example::restarts).range(1, 10000).describe("random restarts");
    s.field("budget", &Example::budget).describe("views; 0 = no limit");
    s.field("lo_m", &Example::lo_m).min(0).with_unit("m").describe("lower bound");
    s.field("hi_m", &Example::hi_m).min(0).with_unit("m").describe("upper bound");
    s.field("verbose", &Example::verbose).describe("log more");
    s.field("planner", &Example::planner).one_of({"RRTConnect", "PRMstar"}).describe("OMPL planner");
    s.field("mode", &Example::mode, {{"fast", Mode::Fast}, {"exact", Mode::Exact}}).describe("how");
    s.field("weight", [](Example& e) -> float& { return e.inner.weight; }).range(0, 1).describe("nested");
    s.field("fraction", &Example::fraction).above(0).max(1).describe("share of samples");
    s.rule("lo_m", [](const Example& e) {
      return e.lo_m < e.hi_m ? std::string() : "lo_m (" + std::to_string(e.lo_m) + ") must be below hi_m";
    });
    return s;
  }();
  return schema;
}

Example bind(const std::string& yaml) { return example_schema().bind(parse_yaml_string(yaml, "x.yaml"), "tour 'x'"); }

std::string bind_error(const std::string& yaml) {
  try {
    bind(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "binding succeeded for:\n" << yaml;
  return {};
}

TEST(OptionSchema, DefaultsComeFromTheMemberInitialisers) {
  const ParameterSchema& s = example_schema().schema();
  ASSERT_EQ(s.specs().size(), 9u);
  EXPECT_EQ(std::get<std::int64_t>(*s.find("restarts")->default_value), 8);
  EXPECT_EQ(std::get<std::string>(*s.find("mode")->default_value), "exact");
  EXPECT_EQ(s.find("mode")->choices, (std::vector<std::string>{"fast", "exact"}));
  EXPECT_DOUBLE_EQ(std::get<double>(*s.find("weight")->default_value), 0.25);
  EXPECT_EQ(s.find("lo_m")->unit, "m");
  EXPECT_EQ(param_constraint_text(*s.find("fraction")), "(0, 1]");
}

TEST(OptionSchema, BindsEveryMember) {
  const Example e =
      bind("restarts: 3\nbudget: 12\nhi_m: 9\nverbose: true\nplanner: PRMstar\nmode: fast\nweight: 0.5\n");
  EXPECT_EQ(e.restarts, 3);
  EXPECT_EQ(e.budget, 12u);
  EXPECT_DOUBLE_EQ(e.hi_m, 9.0);
  EXPECT_TRUE(e.verbose);
  EXPECT_EQ(e.planner, "PRMstar");
  EXPECT_EQ(e.mode, Mode::Fast);
  EXPECT_FLOAT_EQ(e.inner.weight, 0.5f);
  const Example d = bind("{}");
  EXPECT_EQ(d.restarts, 8);
  EXPECT_EQ(d.mode, Mode::Exact);
}

TEST(OptionSchema, ErrorsNameTheLocationTheKeyAndTheRange) {
  EXPECT_EQ(bind_error("restarts: 0\n"),
            "x.yaml:1:11: tour 'x': parameter 'restarts': 0 is out of range [1, 10000] (use a value in [1, 10000])");
  EXPECT_EQ(bind_error("fraction: 0\n"),
            "x.yaml:1:11: tour 'x': parameter 'fraction': 0 is out of range (0, 1] (use a value in (0, 1])");
  EXPECT_NE(
      bind_error("restart: 3\n").find("x.yaml:1:1: tour 'x': unknown parameter 'restart' (did you mean 'restarts'?)"),
      std::string::npos);
  EXPECT_NE(bind_error("mode: fasst\n").find("did you mean 'fast'?"), std::string::npos);
  EXPECT_EQ(bind_error("lo_m: 7\nhi_m: 6\n"), "x.yaml:1:7: tour 'x': lo_m (7.000000) must be below hi_m");
  // Unsigned members take no negative values, narrower ones no values beyond their type.
  EXPECT_NE(bind_error("budget: -1\n").find("out of range >= 0"), std::string::npos);
}

TEST(OptionSchema, ChecksOptionsBuiltInCode) {
  Example e;
  EXPECT_NO_THROW(example_schema().check(e, "tour 'x'"));
  e.inner.weight = 2.0f;
  try {
    example_schema().check(e, "tour 'x'");
    ADD_FAILURE() << "an out-of-range nested member passed";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()),
              "tour 'x': parameter 'weight': 2 is out of range [0, 1] (use a value in [0, 1])");
  }
  e = Example{};
  e.hi_m = std::numeric_limits<double>::infinity();
  EXPECT_THROW(example_schema().check(e, "tour 'x'"), ConfigError);
  e = Example{};
  e.lo_m = 6.0;
  EXPECT_THROW(example_schema().check(e, "tour 'x'"), ConfigError);
  e = Example{};
  e.planner = "nope";
  EXPECT_THROW(example_schema().check(e, "tour 'x'"), ConfigError);
}

}  // namespace
}  // namespace reconplan
