// A tiny sweep through the reconplan executable: the expected rows, columns and plots.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "reconplan/benchmark/sweep_run.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    rows.push_back(fields);
  }
  return rows;
}

TEST(Sweep, TinySceneProducesTheExpectedRows) {
  const std::filesystem::path exe = RECONPLAN_EXECUTABLE;
  if (!std::filesystem::exists(exe)) GTEST_SKIP() << "reconplan executable not built: " << exe;
  SweepPlan plan;
  plan.shared_overrides = {"scene.preset=town-small", "sampling.density_per_m2=0.5", "tour=none",
                           "engine.histogram_subdivisions=1", "engine.orientation_resolution_deg=10"};
  plan.axes = {{"optimizer", {"nadir_grid", "oblique_grid"}}, {"initial_views.altitude_m", {"25", "40"}}};
  plan.seeds = {1};
  plan.parallel = 2;
  const auto out = std::filesystem::temp_directory_path() / "reconplan_sweep_test";
  std::filesystem::remove_all(out);
  const auto runs = expand_sweep(plan);
  const auto rows = run_sweep(exe, plan, runs, out);
  ASSERT_EQ(rows.size(), 4u);
  for (const SweepRow& row : rows) {
    ASSERT_EQ(row.exit_code, 0) << row.run.name << ": see " << (out / (row.run.name + ".log.txt"));
    EXPECT_TRUE(row.summary.is_object());
    EXPECT_GT(row.peak_memory_mb, 1.0);
  }
  const auto table = parse_csv(sweep_csv(plan, rows));
  ASSERT_EQ(table.size(), 5u);
  const auto& header = table[0];
  const auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t views = col("views"), objective = col("objective"), fraction = col("fraction_h_ge_hmax");
  const std::size_t initial = col("initial_objective"), optimize_s = col("stage_optimize_s");
  EXPECT_EQ(table[1][col("optimizer")], "nadir_grid");
  EXPECT_EQ(table[3][col("optimizer")], "oblique_grid");
  EXPECT_EQ(table[2][col("initial_views.altitude_m")], "40");
  for (std::size_t r = 1; r < table.size(); ++r) {
    ASSERT_EQ(table[r].size(), header.size()) << r;
    EXPECT_EQ(table[r][col("status")], "ok");
    EXPECT_GT(std::stoul(table[r][views]), 0u);
    EXPECT_GE(std::stod(table[r][objective]), 0.0);
    const double f = std::stod(table[r][fraction]);
    EXPECT_TRUE(f >= 0.0 && f <= 1.0);
    EXPECT_FALSE(table[r][optimize_s].empty());
  }
  // nadir_grid places its own grid (its altitude_m, 25 m by default) whatever the initial network:
  // the same views and O at both initial altitudes; the oblique grid follows the initial count.
  EXPECT_DOUBLE_EQ(std::stod(table[1][objective]), std::stod(table[2][objective]));
  EXPECT_EQ(table[1][views], table[2][views]);
  EXPECT_NE(table[3][views], table[4][views]);
  // With the initial network's settings (25 m, 80/80) over the same footprint, nadir_grid places
  // exactly the initial network.
  EXPECT_DOUBLE_EQ(std::stod(table[1][objective]), std::stod(table[1][initial]));
  EXPECT_EQ(std::stoul(table[1][views]), rows[0].summary["results"]["initial_views"]["views"].get<std::size_t>());
  // The oblique grid matches the initial network's view count.
  for (int r : {3, 4}) {
    const auto& s = rows[static_cast<std::size_t>(r - 1)].summary["results"];
    EXPECT_EQ(std::stoul(table[static_cast<std::size_t>(r)][views]), s["initial_views"]["views"].get<std::size_t>());
  }
  const auto plots = write_sweep_plots(plan, rows, out);
  ASSERT_EQ(plots.size(), 3u);
  for (const auto& p : plots) EXPECT_GT(std::filesystem::file_size(p), 200u) << p;
}

// A summary.json that is not what reconplan writes (edited, foreign, damaged) fails its run with a
// warning; the CSV and the plots never meet a member of another type (they threw json type errors,
// an "internal error" at the end of a whole sweep).
TEST(Sweep, SummariesWithMembersOfOtherTypesFailTheirRun) {
  const auto out = std::filesystem::temp_directory_path() / "reconplan_sweep_summaries_test";
  std::filesystem::remove_all(out);
  const auto collect = [&](const std::string& name, const std::string& text) {
    std::filesystem::create_directories(out / name);
    std::ofstream(out / name / "summary.json") << text;
    SweepRunSpec run;
    run.name = name;
    return collect_sweep_row(run, out, 0, 1.0);
  };
  const SweepRow good = collect("good", R"({"results": {
      "initial_views": {"views": 4, "figures": {"objective": 9.5}},
      "optimize": {"views": 3, "figures": {"objective": 2.5, "fraction_h_ge_hmax": 0.75, "num_unseen": 2}}},
    "stages": {"optimize": 1.5, "tour": 0.25}})");
  EXPECT_EQ(good.exit_code, 0);
  ASSERT_TRUE(good.figures);
  EXPECT_EQ(good.figures->views, 3u);
  EXPECT_DOUBLE_EQ(good.figures->objective, 2.5);
  EXPECT_DOUBLE_EQ(good.figures->fraction_h_ge_hmax, 0.75);
  EXPECT_EQ(good.figures->num_unseen, 2u);
  EXPECT_DOUBLE_EQ(good.figures->initial_objective, 9.5);
  EXPECT_DOUBLE_EQ(good.figures->stage_seconds.at("optimize"), 1.5);
  EXPECT_EQ(good.figures->stage_seconds.count("trajectory"), 0u);

  for (const char* bad : {R"([1, 2])", R"({"results": 3})", R"({"results": {"optimize": []}})",
                          R"({"results": {"optimize": {"figures": {"objective": "low"}}}})",
                          R"({"results": {"optimize": {"views": -3, "figures": {}}}})",
                          R"({"results": {"optimize": {"figures": {"num_unseen": 1.5}}}})",
                          R"({"results": {"initial_views": {"figures": 7}}})",
                          R"({"results": {"optimize": {"figures": {}}}, "stages": {"optimize": "fast"}})"}) {
    const SweepRow row = collect("bad", bad);
    EXPECT_EQ(row.exit_code, -1) << bad;
    EXPECT_FALSE(row.figures) << bad;
  }
  try {
    sweep_figures(nlohmann::json::parse(R"({"results": {"optimize": {"figures": {"objective": "low"}}}})"), "s.json");
    ADD_FAILURE() << "a string objective was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'s.json': results.optimize.figures.objective: expected a finite number"),
              std::string::npos)
        << e.what();
  }
  // A summary without figures (a run stopped before the views) is no error: its row has none.
  EXPECT_FALSE(sweep_figures(nlohmann::json::parse(R"({"results": {"proxy": {}}})"), "s.json"));

  SweepPlan plan;
  const std::vector<SweepRow> rows = {good, collect("bad", R"({"results": 3})")};
  const auto table = parse_csv(sweep_csv(plan, rows));
  ASSERT_EQ(table.size(), 3u);
  ASSERT_EQ(table[0][3], "objective");
  EXPECT_EQ(table[1][2], "ok");
  EXPECT_EQ(table[1][3], "2.5");
  EXPECT_EQ(table[2][2], "failed(-1)");
  EXPECT_EQ(table[2][3], "");
  EXPECT_EQ(write_sweep_plots(plan, rows, out).size(), 3u);  // from the good row alone
}

}  // namespace
}  // namespace reconplan
