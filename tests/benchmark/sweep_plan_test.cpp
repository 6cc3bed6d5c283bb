// Sweep plans: files, command-line axes, the expansion into runs, and clear errors.
#include <fstream>

#include <gtest/gtest.h>

#include "reconplan/benchmark/sweep_plan.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

TEST(SweepPlan, ExpandsEveryCombinationTimesSeeds) {
  SweepPlan plan;
  plan.shared_overrides = {"tour=none"};
  plan.axes = {{"heuristic", {"smith2018", "furukawa2010"}}, {"optimizer", {"simplex", "nlopt", "nadir_grid"}}};
  plan.seeds = {1, 2};
  const auto runs = expand_sweep(plan);
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(runs[0].name, "run_0000");
  EXPECT_EQ(runs[0].overrides, (std::vector<std::string>{"tour=none", "heuristic=smith2018", "optimizer=simplex", "seed=1"}));
  EXPECT_EQ(runs[1].seed, 2u);
  EXPECT_EQ(runs[2].axis_values, (std::vector<std::string>{"smith2018", "nlopt"}));
  EXPECT_EQ(runs[11].axis_values, (std::vector<std::string>{"furukawa2010", "nadir_grid"}));
  EXPECT_EQ(runs[11].name, "run_0011");
}

TEST(SweepPlan, ReadsAFileAndResolvesTheConfigBesideIt) {
  const auto path = write_temp("reconplan_sweep_test.yaml",
                               "config: base.yaml\nset: [scene.preset=town-small]\naxes:\n  optimizer: [simplex, nlopt]\n"
                               "  engine.h_max: 3\nseeds: [4, 5]\nparallel: 2\n");
  const SweepPlan plan = read_sweep_plan(path);
  EXPECT_EQ(plan.config, path.parent_path() / "base.yaml");
  EXPECT_EQ(plan.shared_overrides, std::vector<std::string>{"scene.preset=town-small"});
  ASSERT_EQ(plan.axes.size(), 2u);
  EXPECT_EQ(plan.axes[1].values, std::vector<std::string>{"3"});
  EXPECT_EQ(plan.seeds, (std::vector<std::uint64_t>{4, 5}));
  EXPECT_EQ(plan.parallel, 2);
  EXPECT_EQ(expand_sweep(plan).size(), 4u);
}

TEST(SweepPlan, BadInputGetsOneClearError) {
  const auto typo = write_temp("reconplan_sweep_typo.yaml", "axis:\n  optimizer: [simplex]\n");
  try {
    read_sweep_plan(typo);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'axes'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(":1:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_sweep_plan(write_temp("reconplan_sweep_seeds.yaml", "seeds: [a]\n")), ConfigError);
  EXPECT_THROW(read_sweep_plan("/nonexistent/sweep.yaml"), InputError);
  EXPECT_THROW(parse_sweep_axis("optimizer"), ConfigError);
  EXPECT_THROW(parse_sweep_axis("optimizer=a,,b"), ConfigError);
  EXPECT_EQ(parse_sweep_axis("initial_views.count=10,20").values, (std::vector<std::string>{"10", "20"}));
  SweepPlan twice;
  twice.axes = {{"optimizer", {"simplex"}}, {"optimizer", {"nlopt"}}};
  EXPECT_THROW(expand_sweep(twice), ConfigError);
  SweepPlan seed_axis;
  seed_axis.axes = {{"seed", {"1", "2"}}};
  EXPECT_THROW(expand_sweep(seed_axis), ConfigError);
}

}  // namespace
}  // namespace reconplan
