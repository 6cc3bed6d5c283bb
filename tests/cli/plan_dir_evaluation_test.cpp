// A plan of a real-format input in real coordinates, end to end through the executable: an aerial
// LAS cloud in UTM 31N (a building on terrain at 300 m), planned, then scored again with
// `reconplan evaluate PLAN_DIR`, which must reproduce the plan's own figures exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "reconplan/io/mesh_io.h"

#include "../io/las_writer.h"
#include "../io/temp_dir.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in, nullptr, false);
}

int run(const std::string& arguments, const fs::path& log) {
  const std::string command = std::string(RECONPLAN_EXECUTABLE) + " " + arguments + " >" + log.string() + " 2>&1";
  return std::system(command.c_str());
}

std::string log_of(const fs::path& log) {
  std::ifstream in(log);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// A 40 × 40 m nadir cloud at 0.5 m spacing: ground at 300 m, a 12 × 10 × 9 m building.
std::vector<test::LasPoint> building_cloud(double east, double north) {
  std::vector<test::LasPoint> points;
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 80; ++j) {
      const double x = i * 0.5, y = j * 0.5;
      const bool roof = x >= 14 && x <= 26 && y >= 15 && y <= 25;
      points.push_back({east + x + 0.0004, north + y + 0.0007, roof ? 309.0 : 300.0, roof ? 6 : 2});
    }
  return points;
}

TEST(PlanDirEvaluation, AUtmLasPlanIsScoredExactlyAsThePlanScoredIt) {
  if (!fs::exists(RECONPLAN_EXECUTABLE)) GTEST_SKIP() << "reconplan executable not built: " << RECONPLAN_EXECUTABLE;
  const test::TempDir dir;
  test::LasSpec spec;
  spec.offset_x = 431000;
  spec.offset_y = 5123000;
  spec.geokeys = {1, 1, 0, 1, 3072, 0, 1, 32631};  // ProjectedCSType = WGS 84 / UTM 31N
  const fs::path cloud = dir.write("site.las", test::make_las(spec, building_cloud(431200, 5123400)));
  const fs::path plan = dir / "plan";
  const std::string sets =
      " --set proxy.source=point_cloud --set proxy.path=" + cloud.string() +
      " --set sampling.density_per_m2=2 --set optimizer.max_iterations=40 --set optimizer.max_time_s=0"
      " --set tour=none --set engine.histogram_subdivisions=1 --set engine.orientation_resolution_deg=10";
  ASSERT_EQ(run("plan -o " + plan.string() + sets, dir / "plan.log"), 0) << log_of(dir / "plan.log");

  const nlohmann::json summary = read_json(plan / "summary.json");
  const nlohmann::json& proxy = summary["results"]["proxy"];
  // The local frame sits at the cloud's rounded centre, in the CRS the file's GeoTIFF keys name.
  EXPECT_EQ(proxy["georeference"]["epsg"], 32631);
  EXPECT_EQ(proxy["georeference"]["origin"], nlohmann::json::array({431220.0, 5123420.0, 0.0}));

  ASSERT_EQ(run("evaluate " + plan.string(), dir / "evaluate.log"), 0) << log_of(dir / "evaluate.log");
  const nlohmann::json evaluation = read_json(plan / "evaluate" / "summary.json");
  const nlohmann::json& planned = summary["results"]["optimize"]["figures"];
  ASSERT_TRUE(planned.is_object());
  EXPECT_EQ(evaluation["figures"], planned) << "evaluate PLAN_DIR must score the plan's own samples and views";
  EXPECT_EQ(evaluation["planned_figures"], planned);
  EXPECT_NE(log_of(dir / "evaluate.log").find("the same figures as the plan's summary.json"), std::string::npos);
  // The samples are the planning surface's: the proxy's closing bottom and skirts are not among them.
  EXPECT_EQ(evaluation["engine"]["samples"], summary["results"]["engine"]["samples"]);

  // A plan config naming the same input (relative to the config file) scores the same samples:
  // evaluate -c uses the config's proxy, not the built-in demo scene.
  dir.write("site.yaml", "proxy:\n  source: point_cloud\n  path: site.las\nsampling:\n  density_per_m2: 2\n");
  ASSERT_EQ(run("evaluate -c " + (dir / "site.yaml").string() + " --views " + (plan / "views.csv").string() + " -o " +
                    (dir / "by_config").string(),
                dir / "config.log"),
            0)
      << log_of(dir / "config.log");
  EXPECT_EQ(read_json(dir / "by_config" / "summary.json")["figures"], planned);
}

TEST(InputCoordinates, AUtmMeshComesBackToTheMillimetreAfterTheProxyStage) {
  if (!fs::exists(RECONPLAN_EXECUTABLE)) GTEST_SKIP() << "reconplan executable not built: " << RECONPLAN_EXECUTABLE;
  const test::TempDir dir;
  // A 20 × 16 × 12 m box with millimetre corners in UTM 32N, as an OBJ whose name says nothing
  // (the reader is chosen by content).
  const Vec3d lo(512345.678, 5333444.444, 312.345), size(20.001, 16.002, 12.003);
  std::string obj;
  std::vector<Vec3d> corners;
  char line[128];
  for (int k = 0; k < 8; ++k) {
    corners.push_back(lo + Vec3d(k & 1 ? size.x() : 0, k & 2 ? size.y() : 0, k & 4 ? size.z() : 0));
    std::snprintf(line, sizeof line, "v %.3f %.3f %.3f\n", corners.back().x(), corners.back().y(), corners.back().z());
    obj += line;
  }
  obj += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  const fs::path input = dir.write("survey_export.txt", obj);
  ASSERT_EQ(run("proxy --input " + input.string() + " -o " + (dir / "out").string(), dir / "log"), 0) << log_of(dir / "log");
  const nlohmann::json stats = read_json(dir / "out" / "proxy.json");
  EXPECT_EQ(stats["source"], "mesh");
  const nlohmann::json& o = stats["georeference"]["origin"];
  const Vec3d origin(o[0].get<double>(), o[1].get<double>(), o[2].get<double>());
  const TriangleMesh proxy = read_mesh(dir / "out" / "proxy.ply");
  ASSERT_EQ(proxy.num_vertices(), 8u);
  for (const Vec3d& c : corners) {
    double nearest = 1e9;
    for (const Vec3f& v : proxy.vertices) nearest = std::min(nearest, (v.cast<double>() + origin - c).norm());
    EXPECT_LT(nearest, 1e-3) << "corner " << c.transpose();
  }
}

// A LAS cloud on a slope (ground class 2 rising 8 m over 40 m, a 9 m building) planned with a
// ceiling 24 m above the take-off ground: the ground comes from the cloud's ground class and no
// waypoint or path sample of the flights rises above the take-off ceiling, although 20 m above the
// upper slope would.
TEST(TakeoffCeiling, NoFlightRisesAboveTheCeilingOverTheTakeoffGround) {
  if (!fs::exists(RECONPLAN_EXECUTABLE)) GTEST_SKIP() << "reconplan executable not built: " << RECONPLAN_EXECUTABLE;
  const test::TempDir dir;
  std::vector<test::LasPoint> points;
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 80; ++j) {
      const double x = i * 0.5, y = j * 0.5, ground = 300.0 + 0.2 * x;
      const bool roof = x >= 14 && x <= 26 && y >= 15 && y <= 25;
      points.push_back({431200 + x, 5123400 + y, roof ? 300.0 + 0.2 * 14 + 9.0 : ground, roof ? 6 : 2});
    }
  test::LasSpec spec;
  spec.offset_x = 431000;
  spec.offset_y = 5123000;
  spec.geokeys = {1, 1, 0, 1, 3072, 0, 1, 32631};
  const fs::path cloud = dir.write("slope.las", test::make_las(spec, points));
  const fs::path plan = dir / "plan";
  const std::string sets =
      " --set proxy.source=point_cloud --set proxy.path=" + cloud.string() +
      " --set sampling.density_per_m2=2 --set optimizer.max_iterations=30 --set initial_views.altitude_m=20"
      " --set airspace.ceiling_above_takeoff_m=24 --set engine.histogram_subdivisions=1"
      " --set engine.orientation_resolution_deg=10";
  ASSERT_EQ(run("plan -o " + plan.string() + sets, dir / "plan.log"), 0) << log_of(dir / "plan.log");
  const nlohmann::json summary = read_json(plan / "summary.json");
  const nlohmann::json& airspace = summary["results"]["airspace"];
  EXPECT_NE(airspace["ground"].dump().find("ground class"), std::string::npos) << airspace["ground"].dump();
  ASSERT_TRUE(airspace.contains("takeoff_ceiling_z")) << airspace.dump();
  const double ceiling = airspace["takeoff_ceiling_z"].get<double>();
  EXPECT_NEAR(ceiling - airspace["takeoff_ground_z"].get<double>(), 24.0, 1e-9);
  const nlohmann::json trajectory = read_json(plan / "trajectory.json");
  double highest = -1e9;
  std::size_t checked = 0;
  for (const auto& flight : trajectory["flights"]) {
    for (const auto& w : flight["waypoints"]) highest = std::max(highest, w["position"][2].get<double>()), ++checked;
    for (const auto& sample : flight["samples"]) highest = std::max(highest, sample[2].get<double>()), ++checked;
  }
  ASSERT_GT(checked, 10u);
  EXPECT_LT(highest, ceiling) << "a flight rises above the take-off ceiling";
  // 20 m above the top of the slope is above the take-off ceiling, so the cap binds: the initial
  // views there were held below it and the flights reach up to it.
  EXPECT_GT(300.0 + 0.2 * 40 + 20.0, ceiling);
  EXPECT_GT(highest, ceiling - 4.0);
}

TEST(PlanDirEvaluation, NamesWhatADirectoryLacks) {
  if (!fs::exists(RECONPLAN_EXECUTABLE)) GTEST_SKIP() << "reconplan executable not built: " << RECONPLAN_EXECUTABLE;
  const test::TempDir dir;
  fs::create_directories(dir / "empty");
  EXPECT_NE(run("evaluate " + (dir / "empty").string(), dir / "log"), 0);
  const std::string log = log_of(dir / "log");
  EXPECT_NE(log.find("is not a complete plan output directory: it has no config.yaml"), std::string::npos) << log;
}

}  // namespace
}  // namespace reconplan
