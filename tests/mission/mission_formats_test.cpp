// Every mission format is parsed back and checked field by field.
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "mission/mission_fixture.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

using testing::MissionFixture;

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, sep)) out.push_back(cell);
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) out.push_back(line);
  return out;
}

TEST(Geodetic, EnuRoundTripAndOrigin) {
  const EnuConverter c(GeodeticOrigin{47.3769, 8.5417, 408.0});
  const Geodetic o = c.to_geodetic(Vec3d::Zero());
  EXPECT_NEAR(o.latitude_deg, 47.3769, 1e-12);
  EXPECT_NEAR(o.longitude_deg, 8.5417, 1e-12);
  EXPECT_NEAR(o.height_m, 408.0, 1e-9);
  for (const Vec3d& p : {Vec3d(110, 0, 0), Vec3d(0, 110, 50), Vec3d(-300, 250, 120), Vec3d(2000, -1500, 30)}) {
    const Geodetic g = c.to_geodetic(p);
    EXPECT_LT((c.to_enu(g) - p).norm(), 1e-6);
  }
  // East is east, north is north: 111 km per degree of latitude, about 75 km per degree of
  // longitude at 47.4° N.
  EXPECT_NEAR((c.to_geodetic(Vec3d(0, 1000, 0)).latitude_deg - 47.3769) * 111'200.0, 1000.0, 5.0);
  EXPECT_GT(c.to_geodetic(Vec3d(1000, 0, 0)).longitude_deg, 8.5417);
  EXPECT_THROW(EnuConverter(GeodeticOrigin{95.0, 0.0, 0.0}), ConfigError);
}

// The items around the NAV_WAYPOINT of a view at index i (the order of mission_formats.h).
void check_view_items(const nlohmann::json& items, std::size_t i, const ViewPose& view, bool px4, double hold) {
  const auto& wp = items.at(i);
  EXPECT_EQ(wp.at("command"), mav::kCmdNavWaypoint);
  EXPECT_EQ(wp.at("frame"), mav::kFrameGlobalRelativeAlt);
  EXPECT_DOUBLE_EQ(wp.at("params")[1].get<double>(), 0.5);  // acceptance radius
  // Home ground at z = 0; heights above take-off are orthometric differences (Earth curvature and
  // the geoid's slope move them by about a millimetre over 100 m of the tangent plane).
  EXPECT_NEAR(wp.at("params")[6].get<double>(), view.position.z(), 1e-2);
  if (px4) {
    EXPECT_DOUBLE_EQ(wp.at("params")[0].get<double>(), hold);
    EXPECT_NEAR(wp.at("params")[3].get<double>(), wrap_yaw_deg(view.yaw_deg), 2e-3);  // true north ≈ +y here
    const auto& gimbal = items.at(i - 1);  // tilts on the way
    EXPECT_EQ(gimbal.at("command"), mav::kCmdDoGimbalManagerPitchYaw);
    EXPECT_EQ(gimbal.at("frame"), mav::kFrameMission);
    EXPECT_DOUBLE_EQ(gimbal.at("params")[0].get<double>(), view.pitch_deg);
    EXPECT_EQ(items.at(i + 1).at("command"), mav::kCmdImageStartCapture);
  } else {
    EXPECT_DOUBLE_EQ(wp.at("params")[0].get<double>(), 0.0);  // the approach
    EXPECT_TRUE(wp.at("params")[3].is_null());
    EXPECT_EQ(items.at(i - 1).at("command"), mav::kCmdConditionYaw);
    const auto& mount = items.at(i + 1);
    EXPECT_EQ(mount.at("command"), mav::kCmdDoMountControl);
    EXPECT_DOUBLE_EQ(mount.at("params")[0].get<double>(), view.pitch_deg);
    EXPECT_EQ(mount.at("params")[6].get<int>(), mav::kMountModeMavlinkTargeting);
    const auto& yaw = items.at(i + 2);
    EXPECT_EQ(yaw.at("command"), mav::kCmdConditionYaw);
    EXPECT_NEAR(yaw.at("params")[0].get<double>(), wrap_yaw_deg(view.yaw_deg), 2e-3);
    EXPECT_DOUBLE_EQ(yaw.at("params")[1].get<double>(), 60.0);  // the vehicle's yaw rate
    EXPECT_EQ(yaw.at("params")[3].get<double>(), 0.0);          // absolute
    EXPECT_EQ(items.at(i + 3).at("command"), mav::kCmdConditionDelay);
    EXPECT_EQ(items.at(i + 4).at("command"), mav::kCmdImageStartCapture);
    const auto& stay = items.at(i + 5);  // the hold at the same place
    EXPECT_EQ(stay.at("command"), mav::kCmdNavWaypoint);
    EXPECT_DOUBLE_EQ(stay.at("params")[0].get<double>(), hold);
    for (int k : {4, 5, 6}) EXPECT_DOUBLE_EQ(stay.at("params")[k].get<double>(), wp.at("params")[k].get<double>());
  }
}

void check_qgc_plan(const MissionFixture& fx, QgcFlavour flavour) {
  const bool px4 = flavour == QgcFlavour::Px4;
  const auto ctx = fx.context();
  for (std::size_t f = 0; f < fx.trajectory.flights.size(); ++f) {
    const nlohmann::json plan = nlohmann::json::parse(qgc_plan(ctx, f, flavour).dump());
    EXPECT_EQ(plan.at("fileType"), "Plan");
    EXPECT_EQ(plan.at("version"), 1);
    const auto& mission = plan.at("mission");
    EXPECT_EQ(mission.at("version"), 2);
    EXPECT_EQ(mission.at("firmwareType"), px4 ? mav::kAutopilotPx4 : mav::kAutopilotArduPilot);
    const auto& home = mission.at("plannedHomePosition");
    const Vec3d home_enu = fx.converter.to_enu({home[0].get<double>(), home[1].get<double>(), fx.origin.height_m});
    EXPECT_LT((home_enu.head<2>() - fx.home.head<2>()).norm(), 1e-6);
    // AMSL (EGM96 here, about 48 m below the ellipsoidal height in Zurich).
    EXPECT_NEAR(home[2].get<double>(), fx.frame->orthometric_height(Vec3d(fx.home.x(), fx.home.y(), 0.0)), 1e-9);
    EXPECT_NEAR(home[2].get<double>(), fx.origin.height_m - 48.0, 3.0);
    const auto& polygon = plan.at("geoFence").at("polygons").at(0);
    EXPECT_TRUE(polygon.at("inclusion").get<bool>());
    ASSERT_EQ(polygon.at("polygon").size(), 4u);
    const auto& corner = polygon.at("polygon")[2];
    const Vec3d corner_enu = fx.converter.to_enu({corner[0].get<double>(), corner[1].get<double>(), fx.origin.height_m});
    EXPECT_NEAR(corner_enu.x(), 110.0, 1e-3);
    EXPECT_NEAR(corner_enu.y(), 110.0, 1e-3);

    const auto& items = mission.at("items");
    ASSERT_GE(items.size(), 3u);
    // The take-off is the first NAV command (ArduPilot's setup items come before it).
    for (const auto& it : items) {
      const int c = it.at("command");
      if (c == mav::kCmdNavWaypoint || c == mav::kCmdNavTakeoff) {
        EXPECT_EQ(c, mav::kCmdNavTakeoff);
        break;
      }
    }
    EXPECT_EQ(items.back().at("command"), mav::kCmdNavLand);
    const Flight& flight = fx.trajectory.flights[f];
    std::size_t photos = 0, next_view = 0;
    for (std::size_t i = 0; i < items.size(); ++i) {
      EXPECT_EQ(items[i].at("type"), "SimpleItem");
      EXPECT_EQ(items[i].at("doJumpId").get<std::size_t>(), i + 1);
      ASSERT_EQ(items[i].at("params").size(), 7u);
      const int command = items[i].at("command");
      if (command == mav::kCmdImageStartCapture) {
        ++photos;
        EXPECT_EQ(items[i].at("params")[2].get<double>(), 1.0);  // one image
      }
      // ArduPilot's second waypoint at a view (after its capture) is checked with the view.
      const bool hold_item = !px4 && i > 0 && items[i - 1].at("command") == mav::kCmdImageStartCapture;
      if (command == mav::kCmdNavWaypoint && !hold_item) {
        // Positions round-trip to the waypoint positions of the flight (the height used here is
        // approximate, which moves the ENU position by well under a millimetre over 100 m).
        const auto& p = items[i].at("params");
        const Vec3d enu =
            fx.converter.to_enu({p[4].get<double>(), p[5].get<double>(), fx.origin.height_m + p[6].get<double>()});
        bool matched = false;
        for (const Waypoint& w : flight.waypoints) {
          if ((w.position.head<2>() - enu.head<2>()).norm() < 2e-3 && std::abs(w.position.z() - p[6].get<double>()) < 1e-2) {
            matched = true;
            if (w.kind == WaypointKind::View) {
              ASSERT_LT(next_view, flight.views.size());
              EXPECT_EQ(static_cast<std::uint32_t>(w.view), flight.views[next_view++]);
              EXPECT_GE(w.hold_s, 3.0);  // settle 1.5 + margin 1, in whole seconds
              check_view_items(items, i, fx.views.at(static_cast<std::size_t>(w.view)), px4, w.hold_s);
            }
          }
        }
        EXPECT_TRUE(matched) << "waypoint item " << i;
      }
    }
    EXPECT_EQ(photos, flight.views.size());
    EXPECT_EQ(next_view, flight.views.size());
  }
}

TEST(QgcPlan, Px4FlavourFieldByField) { check_qgc_plan(MissionFixture(), QgcFlavour::Px4); }
TEST(QgcPlan, ArduPilotFlavourFieldByField) { check_qgc_plan(MissionFixture(), QgcFlavour::ArduPilot); }
TEST(QgcPlan, OnePlanPerFlight) {
  const MissionFixture fx(150.0);
  ASSERT_GT(fx.trajectory.flights.size(), 1u);
  check_qgc_plan(fx, QgcFlavour::Px4);
  EXPECT_THROW(qgc_plan(fx.context(false), 0, QgcFlavour::Px4), Error);
}

TEST(Kml, PathAndCamerasRoundTrip) {
  const MissionFixture fx;
  const std::string kml = kml_document(fx.context());
  EXPECT_EQ(kml.rfind("<?xml", 0), 0u);
  const std::regex coordinates_re("<coordinates>([^<]*)</coordinates>");
  std::vector<std::string> blocks;
  for (auto it = std::sregex_iterator(kml.begin(), kml.end(), coordinates_re); it != std::sregex_iterator(); ++it) {
    blocks.push_back((*it)[1]);
  }
  ASSERT_EQ(blocks.size(), fx.trajectory.flights.size() + fx.views.size());
  // lon,lat,height above sea level (altitudeMode absolute): orthometric.
  auto distance = [&](const std::string& triple, const Vec3d& expected) {
    const auto c = split(triple, ',');
    const Vec3d enu = fx.converter.to_enu({std::stod(c.at(1)), std::stod(c.at(0)), fx.origin.height_m + expected.z()});
    EXPECT_NEAR(std::stod(c.at(2)), fx.frame->orthometric_height(expected), 1e-3);
    return (enu.head<2>() - expected.head<2>()).norm();
  };
  const auto path = split(blocks[0], ' ');
  ASSERT_EQ(path.size(), fx.trajectory.flights[0].waypoints.size());
  for (std::size_t i = 0; i < path.size(); ++i) EXPECT_LT(distance(path[i], fx.trajectory.flights[0].waypoints[i].position), 1e-3);
  std::size_t b = fx.trajectory.flights.size();
  for (const Flight& f : fx.trajectory.flights) {
    for (auto v : f.views) EXPECT_LT(distance(blocks[b++], fx.views[v].position), 1e-3);
  }
}

TEST(GeoJson, PathLineStringsAndCameraPoints) {
  const MissionFixture fx;
  const nlohmann::json doc = nlohmann::json::parse(geojson_document(fx.context()).dump());
  EXPECT_EQ(doc.at("type"), "FeatureCollection");
  std::size_t lines = 0, points = 0;
  for (const auto& feature : doc.at("features")) {
    const auto& geometry = feature.at("geometry");
    if (geometry.at("type") == "LineString") {
      ++lines;
      EXPECT_EQ(feature.at("properties").at("kind"), "path");
    } else {
      ASSERT_EQ(geometry.at("type"), "Point");
      ++points;
      const auto& c = geometry.at("coordinates");
      const auto v = feature.at("properties").at("view").get<std::size_t>();
      const Vec3d enu = fx.converter.to_enu({c[1].get<double>(), c[0].get<double>(), c[2].get<double>()});
      EXPECT_LT((enu - fx.views.at(v).position).norm(), 1e-6);
      EXPECT_DOUBLE_EQ(feature.at("properties").at("pitch_deg").get<double>(), fx.views[v].pitch_deg);
    }
  }
  EXPECT_EQ(lines, fx.trajectory.flights.size());
  EXPECT_EQ(points, fx.views.size());
}

TEST(Litchi, ColumnLayoutAndValues) {
  const MissionFixture fx;
  const auto parts = litchi_csv(fx.context(), 0);
  ASSERT_EQ(parts.size(), 1u);
  const auto lines = lines_of(parts[0]);
  const auto header = split(lines.at(0), ',');
  ASSERT_EQ(header.size(), 46u);
  EXPECT_EQ(header[0], "latitude");
  EXPECT_EQ(header[2], "altitude(m)");
  EXPECT_EQ(header[3], "heading(deg)");
  EXPECT_EQ(header[6], "gimbalmode");
  EXPECT_EQ(header[7], "gimbalpitchangle");
  EXPECT_EQ(header[8], "actiontype1");
  EXPECT_EQ(header[37], "actionparam15");
  EXPECT_EQ(header[38], "altitudemode");
  EXPECT_EQ(header[45], "photo_distinterval");
  const Flight& flight = fx.trajectory.flights[0];
  ASSERT_EQ(lines.size(), 1 + flight.waypoints.size() - 2);
  std::size_t photos = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto cells = split(lines[i], ',');
    ASSERT_EQ(cells.size(), 46u);
    const Waypoint& w = flight.waypoints[i];
    const Vec3d enu = fx.converter.to_enu({std::stod(cells[0]), std::stod(cells[1]), fx.origin.height_m + w.position.z()});
    EXPECT_LT((enu.head<2>() - w.position.head<2>()).norm(), 2e-3);
    EXPECT_NEAR(std::stod(cells[2]), w.position.z(), 0.01);
    EXPECT_NEAR(std::stod(cells[3]), wrap_yaw_deg(w.yaw_deg), 0.051);
    EXPECT_NEAR(std::stod(cells[7]), w.pitch_deg, 0.051);
    EXPECT_EQ(cells[38], "0");  // altitude relative to take-off
    if (w.kind == WaypointKind::View) {
      EXPECT_EQ(cells[8], "0");  // stay for the hold ...
      EXPECT_EQ(cells[9], std::to_string(static_cast<int>(w.hold_s * 1000)));
      EXPECT_EQ(cells[10], "1");  // ... then one photo
      ++photos;
    } else {
      EXPECT_EQ(cells[8], "-1");
    }
  }
  EXPECT_EQ(photos, flight.views.size());
}

TEST(Colmap, CamerasAndWorldToCameraPoses) {
  const MissionFixture fx;
  const auto ctx = fx.context(false);
  const auto camera_lines = lines_of(colmap_cameras_txt(ctx.camera));
  const auto cam = split(camera_lines.back(), ' ');
  ASSERT_EQ(cam.size(), 8u);
  EXPECT_EQ(cam[1], "PINHOLE");
  EXPECT_EQ(std::stoi(cam[2]), ctx.camera.width_px);
  EXPECT_NEAR(std::stod(cam[4]), ctx.camera.focal_length_px(), 1e-6);
  EXPECT_NEAR(std::stod(cam[6]), 0.5 * ctx.camera.width_px, 1e-9);

  std::vector<std::string> data;
  for (const auto& line : lines_of(colmap_images_txt(ctx))) {
    if (!line.empty() && line[0] != '#') data.push_back(line);
  }
  ASSERT_EQ(data.size(), fx.views.size());
  std::vector<std::uint32_t> visit;
  for (const Flight& f : fx.trajectory.flights) visit.insert(visit.end(), f.views.begin(), f.views.end());
  for (std::size_t i = 0; i < data.size(); ++i) {
    const auto c = split(data[i], ' ');
    ASSERT_EQ(c.size(), 10u);
    EXPECT_EQ(std::stoul(c[0]), i + 1);
    const Eigen::Quaterniond q(std::stod(c[1]), std::stod(c[2]), std::stod(c[3]), std::stod(c[4]));
    EXPECT_GE(q.w(), 0.0);
    const Vec3d t(std::stod(c[5]), std::stod(c[6]), std::stod(c[7]));
    const ViewPose& view = fx.views[visit[i]];
    // The camera centre is -R^T t and the optical axis (camera z) is R^T e_z.
    const Eigen::Matrix3d R = q.toRotationMatrix();
    EXPECT_LT((-R.transpose() * t - view.position).norm(), 1e-6);
    EXPECT_LT((R.transpose() * Vec3d::UnitZ() - view.forward()).norm(), 1e-6);
    EXPECT_EQ(c[9], "view_" + std::string(5 - std::to_string(visit[i]).size(), '0') + std::to_string(visit[i]) + ".jpg");
  }
  EXPECT_NE(colmap_points3d_txt().find("POINT3D_ID"), std::string::npos);
  // Another camera's file names: only the extension changes.
  const std::string png = colmap_images_txt(ctx, ".PNG");
  EXPECT_EQ(png.find(".jpg"), std::string::npos);
  EXPECT_NE(png.find(" view_" + std::string(5 - std::to_string(visit[0]).size(), '0') + std::to_string(visit[0]) + ".PNG\n"),
            std::string::npos);
}

}  // namespace
}  // namespace reconplan
