// The staged output directory (pipeline/output_directory.h): an earlier complete output survives
// a failed or interrupted run, stale files do not survive a complete one, two runs cannot share a
// directory, and user data is never replaced.
#include "reconplan/pipeline/output_directory.h"

#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "../io/temp_dir.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

std::string read(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(StagedOutputDirectory, CommitReplacesTheEarlierRunAndDropsItsStaleFiles) {
  const test::TempDir dir;
  const fs::path out = dir / "plan";
  {
    StagedOutputDirectory first(out);
    write(first.staging() / "summary.json", "{\"run\": 1}");
    write(first.staging() / "trajectory.json", "{}");
    EXPECT_FALSE(fs::exists(out)) << "nothing appears before the run is complete";
    first.commit();
  }
  {
    StagedOutputDirectory second(out);
    write(second.staging() / "summary.json", "{\"run\": 2}");  // tour: none, no trajectory
    EXPECT_EQ(read(out / "summary.json"), "{\"run\": 1}") << "the earlier output is intact meanwhile";
    second.commit();
  }
  EXPECT_EQ(read(out / "summary.json"), "{\"run\": 2}");
  EXPECT_FALSE(fs::exists(out / "trajectory.json")) << "a stale file of the earlier run survived";
  EXPECT_FALSE(fs::exists(dir / ".plan.incomplete"));
}

TEST(StagedOutputDirectory, FailedRunRemovesTheParentsItCreatedButNoOthers) {
  const test::TempDir dir;
  { StagedOutputDirectory failing(dir / "out" / "city" / "plan"); }  // e.g. a mistyped input
  EXPECT_FALSE(fs::exists(dir / "out")) << "a failed run left the parents it created";
  EXPECT_TRUE(fs::is_directory(dir / ".")) << "a parent that existed before was removed";

  fs::create_directories(dir / "kept");
  {
    StagedOutputDirectory failing(dir / "kept" / "new" / "plan");
    write(dir / "kept" / "new" / "notes.txt", "written by someone else meanwhile");
  }
  EXPECT_TRUE(fs::exists(dir / "kept" / "new" / "notes.txt")) << "a parent that is not empty must stay";

  {
    StagedOutputDirectory complete(dir / "done" / "plan");
    write(complete.staging() / "summary.json", "{}");
    complete.commit();
  }
  EXPECT_TRUE(fs::exists(dir / "done" / "plan" / "summary.json"));
}

TEST(StagedOutputDirectory, FailedRunLeavesTheEarlierOutputAndNoStaging) {
  const test::TempDir dir;
  const fs::path out = dir / "plan";
  {
    StagedOutputDirectory first(out);
    write(first.staging() / "summary.json", "good");
    first.commit();
  }
  {
    StagedOutputDirectory failing(out);
    write(failing.staging() / "config.yaml", "half");
  }  // destroyed without commit: the run threw
  EXPECT_EQ(read(out / "summary.json"), "good");
  EXPECT_FALSE(fs::exists(out / "config.yaml"));
  EXPECT_FALSE(fs::exists(dir / ".plan.incomplete"));
}

TEST(StagedOutputDirectory, InterruptedRunIsKeptBesideAsPartialAndARerunClearsIt) {
  const test::TempDir dir;
  const fs::path out = dir / "plan";
  {
    StagedOutputDirectory interrupted(out);
    write(interrupted.staging() / "views.csv", "partial views");
    EXPECT_EQ(interrupted.keep_partial(), dir / "plan.partial");
  }
  EXPECT_FALSE(fs::exists(out)) << "an interrupted run must not look complete";
  EXPECT_EQ(read(dir / "plan.partial" / "views.csv"), "partial views");
  {
    StagedOutputDirectory rerun(out);
    write(rerun.staging() / "summary.json", "complete");
    rerun.commit();
  }
  EXPECT_EQ(read(out / "summary.json"), "complete");
  EXPECT_FALSE(fs::exists(dir / "plan.partial"));
}

TEST(StagedOutputDirectory, SecondRunIntoTheSameDirectoryIsRefused) {
  const test::TempDir dir;
  StagedOutputDirectory first(dir / "plan");
  try {
    StagedOutputDirectory second(dir / "plan/");
    FAIL() << "two runs share a directory";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another reconplan run"), std::string::npos) << e.what();
  }
}

TEST(StagedOutputDirectory, RefusesFilesAndDirectoriesThatAreNotReconplanOutputs) {
  const test::TempDir dir;
  write(dir / "file", "x");
  EXPECT_THROW(StagedOutputDirectory(dir / "file"), InputError);
  fs::create_directories(dir / "data");
  write(dir / "data" / "survey.las", "the user's data");
  try {
    StagedOutputDirectory user_data(dir / "data");
    FAIL() << "would replace the user's data";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no earlier reconplan output"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(dir / "data" / "survey.las"), "the user's data");
  fs::create_directories(dir / "empty");
  EXPECT_NO_THROW(StagedOutputDirectory(dir / "empty"));
}

TEST(StagedOutputDirectory, LeavesNoLockFileBehindAndTheNextRunLocksAgain) {
  const test::TempDir dir;
  for (int run = 0; run < 2; ++run) {
    StagedOutputDirectory output(dir / "plan");
    EXPECT_TRUE(fs::exists(dir / ".plan.lock"));
    write(output.staging() / "summary.json", "{}");
    if (run == 0) output.commit();  // the second run fails: the lock goes with it too
  }
  EXPECT_FALSE(fs::exists(dir / ".plan.lock")) << "a finished run left its lock file";
  EXPECT_FALSE(fs::exists(dir / ".plan.incomplete"));
  // A lock file left by a killed run is taken over, and removed at the end.
  write(dir / ".plan.lock", "");
  { StagedOutputDirectory output(dir / "plan"); }
  EXPECT_FALSE(fs::exists(dir / ".plan.lock"));
}

TEST(StagedOutputDirectory, ACommandsOwnMarkerMakesItsEarlierOutputReplaceable) {
  const test::TempDir dir;
  fs::create_directories(dir / "proxy");
  write(dir / "proxy" / "proxy.json", "{}");
  EXPECT_THROW(StagedOutputDirectory(dir / "proxy"), InputError) << "no summary.json: not a plan output";
  StagedOutputDirectory proxy(dir / "proxy", "proxy.json");
  write(proxy.staging() / "proxy.json", "{\"run\": 2}");
  proxy.commit();
  EXPECT_EQ(read(dir / "proxy" / "proxy.json"), "{\"run\": 2}");
}

TEST(StagedOutputDirectory, RefusesToReplaceADirectoryHoldingAnInput) {
  const test::TempDir dir;
  fs::create_directories(dir / "plan");
  write(dir / "plan" / "summary.json", "{}");
  StagedOutputDirectory output(dir / "plan");
  try {
    output.refuse_to_replace(dir / "plan", "plan directory");
    FAIL() << "export -o PLAN_DIR would replace the plan by its missions";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds the plan directory"), std::string::npos) << e.what();
  }
  EXPECT_THROW(output.refuse_to_replace(dir / "plan" / "sub" / ".." / "cloud.ply", "input"), InputError);
  EXPECT_NO_THROW(output.refuse_to_replace(dir / "planned.ply", "input")) << "a sibling sharing the prefix";
  EXPECT_NO_THROW(output.refuse_to_replace(dir / "cloud.ply", "input"));
  EXPECT_NO_THROW(output.refuse_to_replace({}, "input"));
}

TEST(StagedOutputDirectory, RebasesTheStagingPathsOfASummary) {
  const test::TempDir dir;
  StagedOutputDirectory output(dir / "plan");
  nlohmann::json summary = {{"outputs", {{"views", (output.staging() / "views.csv").string()}}},
                            {"list", {(output.staging() / "a.kml").string(), "elsewhere/a.kml"}}};
  output.rebase_paths(summary);
  EXPECT_EQ(summary["outputs"]["views"], (dir / "plan" / "views.csv").string());
  EXPECT_EQ(summary["list"][0], (dir / "plan" / "a.kml").string());
  EXPECT_EQ(summary["list"][1], "elsewhere/a.kml");
}

}  // namespace
}  // namespace reconplan
