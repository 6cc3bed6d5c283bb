// docs/parameters.md is generated from the parameter schemas (`reconplan parameters`); these tests
// fail when the checked-in page is stale, so a changed default or range cannot be documented wrong.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../io/temp_dir.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The page as `reconplan parameters` writes it now, with the build's plugins only.
std::string generated_page(const test::TempDir& dir) {
  const fs::path out = dir / "parameters.md";
  const std::string command = "env -u RECONPLAN_PLUGIN_PATH " + std::string(RECONPLAN_EXECUTABLE) + " parameters -o " +
                              out.string() + " > " + (dir / "log.txt").string() + " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << read_text(dir / "log.txt");
  return read_text(out);
}

TEST(ParametersDoc, CheckedInFileIsCurrent) {
  if (!fs::exists(RECONPLAN_EXECUTABLE)) GTEST_SKIP() << "reconplan executable not built: " << RECONPLAN_EXECUTABLE;
  const test::TempDir dir;
  const std::string generated = generated_page(dir);
  const std::string checked_in = read_text(fs::path(RECONPLAN_SOURCE_DIR) / "docs" / "parameters.md");
  if (generated == checked_in) return;
  std::istringstream a(generated), b(checked_in);
  std::string line_a, line_b;
  int line = 0;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(a, line_a));
    const bool more_b = static_cast<bool>(std::getline(b, line_b));
    ++line;
    if (!more_a && !more_b) break;
    if (line_a != line_b || more_a != more_b) break;
  }
  ADD_FAILURE() << "docs/parameters.md is stale (first difference at line " << line << ":\n  checked in: " << line_b
                << "\n  generated:  " << line_a
                << ")\nregenerate it with: build/bin/reconplan parameters -o docs/parameters.md";
}

TEST(ParametersDoc, ListsEverySectionAndPluginFromTheSchemas) {
  if (!fs::exists(RECONPLAN_EXECUTABLE)) GTEST_SKIP() << "reconplan executable not built: " << RECONPLAN_EXECUTABLE;
  const test::TempDir dir;
  const std::string page = generated_page(dir);
  for (const char* heading :
       {"### `scene`", "### `proxy`", "### `camera`", "### `sampling`", "### `engine`", "### `airspace`",
        "### `initial_views`", "### `trajectory`", "### `flights`", "### `mission`", "### heuristic `smith2018`",
        "### backend `cpu`", "### optimizer `simplex`", "### tour `two_opt`"}) {
    EXPECT_NE(page.find(heading), std::string::npos) << heading;
  }
  // A default, a range with an open end and a unit, as the schema declares them.
  EXPECT_NE(page.find("| `target_fraction` | real | `0.95` | (0, 1] |  |"), std::string::npos);
  EXPECT_NE(page.find("| `min_distance_m` | real | `2.5` | [0, 1000] | m |"), std::string::npos);
  EXPECT_EQ(page.find(".so"), std::string::npos) << "library paths differ between machines";
}

}  // namespace
}  // namespace reconplan
