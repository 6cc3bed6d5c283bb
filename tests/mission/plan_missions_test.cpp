// plan_missions / write_missions: which files are written, with and without a geodetic origin.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "mission/mission_fixture.h"
#include "reconplan/io/view_io.h"
#include "reconplan/mission/plan_missions.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;
using testing::MissionFixture;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("reconplan_mission_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

TEST(PlanMissions, WritesEveryFormatWithAGeodeticOrigin) {
  const MissionFixture fx(150.0);
  PlanMissionOptions options;
  options.flights.max_flight_time_s = 140.0;
  options.mission.geodetic_origin = fx.origin;
  options.mission.flavours = {"px4", "ardupilot"};
  const fs::path dir = fresh_dir("all");
  const auto tour = testing::fixture_tour(fx.views, fx.home, &fx.airspace);
  const MissionSummary summary = plan_missions(fx.views, tour, &fx.airspace, camera_preset("sony-nex7"), options, dir);
  EXPECT_TRUE(summary.skipped.empty());
  const std::size_t flights = summary.trajectory.flights.size();
  ASSERT_GT(flights, 1u);
  for (const char* f : {"views.csv", "views.json", "trajectory.csv", "trajectory.json", "mission.kml", "mission.geojson",
                        "colmap/cameras.txt", "colmap/images.txt", "colmap/points3D.txt", "qgc/flight_01.px4.plan",
                        "qgc/flight_01.ardupilot.plan", "litchi/flight_01.csv"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  EXPECT_TRUE(fs::exists(dir / ("qgc/flight_0" + std::to_string(flights) + ".px4.plan")));
  // The views file is a views file that the io module reads back.
  const auto back = read_views(dir / "views.csv");
  ASSERT_EQ(back.size(), fx.views.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_LT((back[i].position - fx.views[i].position).norm(), 1e-9);
    EXPECT_DOUBLE_EQ(back[i].yaw_deg, fx.views[i].yaw_deg);
  }
  // trajectory.json round-trips into the same flights.
  std::ifstream in(dir / "trajectory.json");
  const Trajectory t = trajectory_from_json(nlohmann::json::parse(in));
  ASSERT_EQ(t.flights.size(), flights);
  EXPECT_EQ(t.flights[0].views, summary.trajectory.flights[0].views);
  const nlohmann::json s = summary.to_json();
  EXPECT_EQ(s.at("num_flights").get<std::size_t>(), flights);
  EXPECT_EQ(s.at("images").get<std::size_t>(), fx.views.size());
  fs::remove_all(dir);
}

TEST(PlanMissions, WithoutOriginOnlyEnuOutputsAndSkipsAreReported) {
  const MissionFixture fx;
  const fs::path dir = fresh_dir("enu");
  MissionOptions mission;  // all formats, no origin
  const MissionSummary summary =
      write_missions(fx.views, fx.trajectory, camera_preset("sony-nex7"), mission, FlightOptions{}, std::nullopt, dir);
  ASSERT_EQ(summary.skipped.size(), 4u);
  for (const auto& s : summary.skipped) EXPECT_NE(s.find("geodetic_origin"), std::string::npos) << s;
  EXPECT_TRUE(fs::exists(dir / "views.csv"));
  EXPECT_TRUE(fs::exists(dir / "colmap/images.txt"));
  EXPECT_FALSE(fs::exists(dir / "qgc"));
  EXPECT_FALSE(fs::exists(dir / "mission.kml"));
  std::ifstream in(dir / "views.csv");
  std::string comment, header;
  std::getline(in, comment);
  std::getline(in, header);
  EXPECT_EQ(header, "id,x,y,z,yaw_deg,pitch_deg,flight,order");
  fs::remove_all(dir);
}

TEST(PlanMissions, OptionsFromConfig) {
  const auto root = parse_yaml_string(
      "trajectory:\n  sample_spacing_m: 0.25\n"
      "flights:\n  max_flight_time_s: 600\n  home: [1, 2, 3]\n"
      "mission:\n  geodetic_origin: {lat: 47.1, lon: 8.2, h: 400}\n  formats: [qgc, kml]\n  flavour: both\n"
      "  colmap_image_extension: .JPG\n",
      "plan.yaml");
  const PlanMissionOptions o = PlanMissionOptions::from_config(root);
  EXPECT_DOUBLE_EQ(o.trajectory.sample_spacing_m, 0.25);
  EXPECT_DOUBLE_EQ(o.flights.max_flight_time_s, 600.0);
  ASSERT_TRUE(o.mission.geodetic_origin.has_value());
  EXPECT_DOUBLE_EQ(o.mission.geodetic_origin->latitude_deg, 47.1);
  EXPECT_EQ(o.mission.formats, (std::vector<std::string>{"qgc", "kml"}));
  EXPECT_EQ(o.mission.flavours, (std::vector<std::string>{"px4", "ardupilot"}));
  EXPECT_EQ(o.mission.colmap_image_extension, ".JPG");
  const PlanMissionOptions defaults = PlanMissionOptions::from_config(parse_yaml_string("seed: 1\n", "d.yaml"));
  EXPECT_FALSE(defaults.mission.geodetic_origin.has_value());
  EXPECT_EQ(defaults.mission.formats, MissionOptions::all_formats());
  EXPECT_EQ(defaults.mission.colmap_image_extension, ".jpg");
  EXPECT_THROW(PlanMissionOptions::from_config(parse_yaml_string("mission:\n  colmap_image_extension: jpg\n", "b.yaml")),
               ConfigError);  // without the dot
  try {
    PlanMissionOptions::from_config(parse_yaml_string("mission:\n  formats: [qgc, kmz]\n", "bad.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml:2"), std::string::npos) << what;
    EXPECT_NE(what.find("kml"), std::string::npos) << what;  // the suggestion
  }
  EXPECT_THROW(PlanMissionOptions::from_config(parse_yaml_string("mission:\n  geodetic_origin: {lat: 100, lon: 0}\n", "b.yaml")),
               ConfigError);
  EXPECT_THROW(PlanMissionOptions::from_config(parse_yaml_string("mission:\n  flavor: px4\n", "b.yaml")), ConfigError);
  // An origin height no survey has (a fuzzed plan had 4e62 m) is refused where it is written.
  try {
    PlanMissionOptions::from_config(
        parse_yaml_string("mission:\n  geodetic_origin:\n    lat: 47\n    lon: 8\n    h: 4.2e62\n", "h.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("h.yaml:5"), std::string::npos) << what;
    EXPECT_NE(what.find("[-12000, "), std::string::npos) << what;  // the allowed range
  }
  EXPECT_THROW((GeodeticOrigin{47, 8, -12'001}.check()), ConfigError);
  EXPECT_NO_THROW((GeodeticOrigin{47, 8, -400}.check()));  // the Dead Sea shore
}

TEST(PlanMissions, BadInputGetsAClearError) {
  const MissionFixture fx;
  const fs::path dir = fresh_dir("bad");
  EXPECT_THROW(plan_missions({}, TourResult{}, &fx.airspace, camera_preset("sony-nex7"), {}, dir), InputError);
  // Home inside the wall: the tour's first leg starts there.
  auto tour = testing::fixture_tour(fx.views, fx.home, &fx.airspace);
  tour.legs.front().front() = Vec3d(55, 50, 10);
  EXPECT_THROW(plan_missions(fx.views, tour, &fx.airspace, camera_preset("sony-nex7"), {}, dir), InputError);
  EXPECT_FALSE(fs::exists(dir / "trajectory.json"));  // nothing is written for a failed plan
  fs::remove_all(dir);
}

}  // namespace
}  // namespace reconplan
