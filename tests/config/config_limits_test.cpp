// Limits of config documents (issue 20): an alias bomb, deep nesting and an unclosed quote are
// ConfigErrors with a location, not an exhausted machine or silently swallowed text.
#include <gtest/gtest.h>

#include <string>

#include "reconplan/config/config_node.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

std::string config_error_of(const std::string& text) {
  try {
    parse_yaml_string(text, "c.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return {};
}

TEST(ConfigLimits, AliasBombIsStoppedEarly) {
  // Ten levels of ten aliases each: 10^10 values once expanded.
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 10; ++level) {
    const std::string prev = "*l" + std::to_string(level - 1);
    text += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", " : "") + prev;
    text += "]\n";
  }
  const std::string message = config_error_of(text);
  EXPECT_NE(message.find("c.yaml:"), std::string::npos) << message;
  EXPECT_NE(message.find("aliases expanding"), std::string::npos) << message;
}

TEST(ConfigLimits, ModestAliasesStillWork) {
  const ConfigNode node = parse_yaml_string("a: &a {x: 1}\nb: *a\n", "c.yaml");
  EXPECT_EQ(node.at("b").at("x").as_int(), 1);
}

TEST(ConfigLimits, DeepNestingIsAnError) {
  std::string text = "x:\n";
  for (int i = 0; i < 80; ++i) text += std::string(2 * (i + 1), ' ') + "k" + std::to_string(i) + ":\n";
  EXPECT_NE(config_error_of(text).find("nested deeper than 64"), std::string::npos);
}

TEST(ConfigLimits, UnclosedQuoteIsASyntaxErrorAtTheQuote) {
  // yaml-cpp reads `"out/x` followed by a newline as the string "out/x ".
  const std::string message = config_error_of("seed: 1\noutput_dir: \"out/x\nscene: {}\n");
  EXPECT_NE(message.find("c.yaml:2:13"), std::string::npos) << message;
  EXPECT_NE(message.find("never closed"), std::string::npos) << message;
  EXPECT_NE(config_error_of("a: 'it''s\n").find("never closed"), std::string::npos);
}

TEST(ConfigLimits, ClosedQuotesWithEscapesAndLineBreaksAreFine) {
  const ConfigNode node = parse_yaml_string("a: 'it''s'\nb: \"say \\\"hi\\\"\"\nc: \"two\n  lines\"\n", "c.yaml");
  EXPECT_EQ(node.at("a").text(), "it's");
  EXPECT_EQ(node.at("b").text(), "say \"hi\"");
  EXPECT_EQ(node.at("c").text(), "two lines");
}

}  // namespace
}  // namespace reconplan
