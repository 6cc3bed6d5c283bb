// Every pitch in every written file lies within the camera's gimbal range, and Litchi's speeds
// keep heading and gimbal turns within their rates. The files are parsed as their readers would.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "mission/mission_fixture.h"
#include "reconplan/mission/plan_missions.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;
using testing::MissionFixture;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::vector<std::string>> csv_rows(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream text(read_text(path));
  std::string line;
  while (std::getline(text, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    rows.push_back(std::move(cells));
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<std::size_t>(it - header.begin());
}

// A plan whose views ask for pitches the gimbal cannot reach (+50°, the spline would carry them
// onto the via-points too).
struct SteepFixture : MissionFixture {
  SteepFixture() {
    for (std::size_t i = 0; i < views.size(); i += 3) views[i].pitch_deg = 50.0;
    trajectory = plan_trajectory(views, testing::fixture_tour(views, home, &airspace), &airspace, home, {}, flight_options);
  }
};

TEST(MissionGimbal, NoPitchOutsideTheGimbalRangeInAnyFile) {
  const SteepFixture fx;
  const Gimbal& gimbal = fx.flight_options.gimbal;
  ASSERT_DOUBLE_EQ(gimbal.max_pitch_deg, 30.0);
  MissionOptions mission;
  mission.geodetic_origin = fx.origin;
  mission.flavours = {"px4", "ardupilot"};
  const fs::path dir = fs::temp_directory_path() / ("reconplan_gimbal_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const MissionSummary summary = write_missions(fx.views, fx.trajectory, camera_preset("sony-nex7"), mission,
                                                fx.flight_options, fx.airspace.bounds(), dir);
  std::size_t checked = 0, at_stop = 0;
  auto check = [&](double pitch, const std::string& where) {
    ++checked;
    EXPECT_GE(pitch, gimbal.min_pitch_deg - 0.05) << where;
    EXPECT_LE(pitch, gimbal.max_pitch_deg + 0.05) << where;
    if (std::abs(pitch - gimbal.max_pitch_deg) < 0.05) ++at_stop;
  };
  std::set<std::string> formats;
  for (const fs::path& file : summary.files) {
    const std::string name = file.filename().string();
    const std::string where = file.string();
    // Parsed into a named value: a range-for over a member of a temporary json reads freed memory
    // (the temporary dies before the loop body; ASan found it here).
    const std::string ext = file.extension().string();
    const nlohmann::json doc =
        ext == ".json" || ext == ".plan" || ext == ".geojson" ? nlohmann::json::parse(read_text(file)) : nlohmann::json();
    if (name == "views.csv" || name == "trajectory.csv") {
      const auto rows = csv_rows(file);
      const std::size_t c = column(rows.at(0), "pitch_deg");
      for (std::size_t i = 1; i < rows.size(); ++i) check(std::stod(rows[i].at(c)), where);
      formats.insert(name);
    } else if (name == "views.json") {
      for (const auto& v : doc.at("views")) check(v.at("pitch_deg"), where);
      formats.insert(name);
    } else if (name == "trajectory.json") {
      for (const auto& f : doc.at("flights")) {
        for (const auto& w : f.at("waypoints")) check(w.at("pitch_deg"), where);
        for (const auto& s : f.at("samples")) check(s.at(4), where);
      }
      formats.insert(name);
    } else if (file.extension() == ".plan") {
      for (const auto& item : doc.at("mission").at("items")) {
        const int c = item.at("command");
        if (c == mav::kCmdDoGimbalManagerPitchYaw || c == mav::kCmdDoMountControl) check(item.at("params")[0], where);
      }
      formats.insert(name.find("ardupilot") != std::string::npos ? "ardupilot" : "px4");
    } else if (name == "mission.kml") {
      const std::string kml = read_text(file);
      const std::regex pitch_re("pitch (-?[0-9.]+) deg");
      for (auto it = std::sregex_iterator(kml.begin(), kml.end(), pitch_re); it != std::sregex_iterator(); ++it) {
        check(std::stod((*it)[1]), where);
      }
      formats.insert(name);
    } else if (name == "mission.geojson") {
      for (const auto& feature : doc.at("features")) {
        if (feature.at("properties").contains("pitch_deg")) check(feature.at("properties").at("pitch_deg"), where);
      }
      formats.insert(name);
    } else if (file.parent_path().filename() == "litchi") {
      const auto rows = csv_rows(file);
      const std::size_t c = column(rows.at(0), "gimbalpitchangle");
      for (std::size_t i = 1; i < rows.size(); ++i) check(std::stod(rows[i].at(c)), where);
      formats.insert("litchi");
    } else if (name == "images.txt") {
      // COLMAP: the optical axis R^T e_z of each camera; its elevation is the pitch.
      std::stringstream text(read_text(file));
      std::string line;
      while (std::getline(text, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::stringstream ls(line);
        double qw, qx, qy, qz;
        ls >> qw >> qw >> qx >> qy >> qz;  // IMAGE_ID, QW, QX, QY, QZ
        const Eigen::Matrix3d R = Eigen::Quaterniond(qw, qx, qy, qz).toRotationMatrix();
        check(std::asin(std::clamp((R.transpose() * Vec3d::UnitZ()).z(), -1.0, 1.0)) * 180.0 / M_PI, where);
      }
      formats.insert(name);
    }
  }
  for (const char* f : {"views.csv", "views.json", "trajectory.csv", "trajectory.json", "px4", "ardupilot", "mission.kml",
                        "mission.geojson", "litchi", "images.txt"}) {
    EXPECT_TRUE(formats.count(f)) << f << " was not written or not parsed";
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_GT(at_stop, 0u) << "the steep views are clamped to the gimbal's stop";
  fs::remove_all(dir);
}

TEST(MissionGimbal, LitchiSpeedsKeepTurnsWithinTheirRates) {
  const MissionFixture fx;
  const auto ctx = fx.context();
  for (std::size_t f = 0; f < fx.trajectory.flights.size(); ++f) {
    std::vector<std::vector<std::string>> rows;
    for (const std::string& part : litchi_csv(ctx, f)) {
      std::stringstream text(part);
      std::string line;
      std::getline(text, line);  // header
      while (std::getline(text, line)) {
        std::vector<std::string> cells;
        std::stringstream ls(line);
        std::string cell;
        while (std::getline(ls, cell, ',')) cells.push_back(cell);
        rows.push_back(std::move(cells));
      }
    }
    const Flight& flight = fx.trajectory.flights[f];
    ASSERT_EQ(rows.size() + 2, flight.waypoints.size());
    for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
      // Distance from the waypoints (positions are checked elsewhere); heading and pitch from the file.
      const double length = (flight.waypoints[i + 2].position - flight.waypoints[i + 1].position).norm();
      const double speed = std::stod(rows[i].at(39));
      ASSERT_GT(speed, 0.0);
      EXPECT_LE(speed, ctx.max_speed_mps + 1e-9);
      const double time = length / speed;
      const double turn = std::abs(std::remainder(std::stod(rows[i + 1][3]) - std::stod(rows[i][3]), 360.0));
      const double tilt = std::abs(std::stod(rows[i + 1][7]) - std::stod(rows[i][7]));
      if (speed > 0.1 + 1e-9) {  // Litchi's slowest speed bounds the rest
        // Speeds are written with two decimals: 1 % and the heading's 0.1° rounding as slack.
        EXPECT_LE(turn, ctx.yaw_rate_deg_s * time * 1.01 + 0.2) << "row " << i;
        EXPECT_LE(tilt, ctx.gimbal.rate_deg_s * time * 1.01 + 0.2) << "row " << i;
      }
    }
  }
}

}  // namespace
}  // namespace reconplan
