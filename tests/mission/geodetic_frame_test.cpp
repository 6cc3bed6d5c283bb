// GeodeticFrame: CRS frames through PROJ and the tangent plane; headings, heights and the refusal
// of ballpark transformations. (The file-by-file check against pyproj is georeference_check.py.)
#include <cmath>

#include <gtest/gtest.h>

#include "reconplan/mission/geodetic.h"
#include "reconplan/mission/mission_options.h"
#include "reconplan/config/config_node.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

proxy::Georeference crs(int epsg, Vec3d origin) {
  proxy::Georeference g;
  g.epsg = epsg;
  g.crs_name = "EPSG:" + std::to_string(epsg);
  g.origin = origin;
  return g;
}

// UTM 31N at 47° N, 7.5° E: 4.5° east of the central meridian (3° E). Easting/northing of that
// point (pyproj), rounded.
const Vec3d kUtm31At7p5E(842'091.0, 5'214'999.0, 0.0);

TEST(GeodeticFrame, UtmFarFromItsMeridianGivesTrueBearings) {
  const auto frame = make_crs_frame(crs(32631, kUtm31At7p5E), "auto");
  const Geodetic o = frame->to_geodetic(Vec3d::Zero());
  EXPECT_NEAR(o.latitude_deg, 47.0, 1e-3);
  EXPECT_NEAR(o.longitude_deg, 7.5, 1e-3);
  // Grid north points east of true north here by the convergence, about
  // atan(tan(λ − λ0)·sin φ) = 3.29°: a grid yaw of 0 is a true bearing of about 3.29°.
  const double gamma = std::atan(std::tan(4.5 * M_PI / 180) * std::sin(47.0 * M_PI / 180)) * 180 / M_PI;
  EXPECT_NEAR(frame->true_heading_deg(Vec3d::Zero(), 0.0), gamma, 0.02);
  EXPECT_NEAR(frame->true_heading_deg(Vec3d::Zero(), 90.0), 90.0 + gamma, 0.02);
  // A 10 km northward grid offset therefore moves east in longitude.
  EXPECT_GT(frame->to_geodetic(Vec3d(0, 10'000, 0)).longitude_deg, o.longitude_deg + 0.005);
  // Horizontal-only CRS: heights taken as EGM96 (warned), orthometric = the input's z.
  EXPECT_EQ(frame->orthometric_datum(), "EGM96 height");
  EXPECT_DOUBLE_EQ(frame->orthometric_height(Vec3d(5, 5, 480.0)), 480.0);
  EXPECT_TRUE(frame->has_ellipsoidal_heights());
  ASSERT_FALSE(frame->warnings().empty());
  EXPECT_NE(frame->warnings().front().find("no vertical datum"), std::string::npos);
  // EGM96 geoid undulation there: about +49 m (ellipsoid below the geoid by that much: h = H + N).
  EXPECT_NEAR(frame->to_geodetic(Vec3d(0, 0, 480.0)).height_m - 480.0, 49.0, 3.0);
}

TEST(GeodeticFrame, EllipsoidalInputsGetEgm96OrthometricHeights) {
  const auto frame = make_crs_frame(crs(32631, kUtm31At7p5E), "ellipsoidal");
  EXPECT_TRUE(frame->warnings().empty());
  EXPECT_NEAR(frame->to_geodetic(Vec3d(0, 0, 500.0)).height_m, 500.0, 1e-6);  // WGS 84: no datum shift
  EXPECT_NEAR(500.0 - frame->orthometric_height(Vec3d(0, 0, 500.0)), 49.0, 3.0);
}

TEST(GeodeticFrame, NapWithoutTheDutchGridHasNoEllipsoidalHeights) {
  // EPSG:7415 = RD New + NAP height; Debian's proj-data lacks the NAP geoid grid.
  const auto frame = make_crs_frame(crs(7415, Vec3d(81'000, 455'000, 0)), "auto");
  ASSERT_FALSE(frame->has_ellipsoidal_heights());
  EXPECT_NE(frame->ellipsoidal_unavailable().find("nlgeo2018"), std::string::npos) << frame->ellipsoidal_unavailable();
  EXPECT_NE(frame->ellipsoidal_unavailable().find("PROJ_DATA"), std::string::npos);
  EXPECT_TRUE(std::isnan(frame->to_geodetic(Vec3d::Zero()).height_m));
  // Orthometric heights are the input's own NAP heights, exact.
  EXPECT_DOUBLE_EQ(frame->orthometric_height(Vec3d(0, 0, 12.5)), 12.5);
  EXPECT_EQ(frame->orthometric_datum(), "NAP height");
  // Latitude/longitude still come (Den Haag), from the horizontal transformation.
  const Geodetic g = frame->to_geodetic(Vec3d::Zero());
  EXPECT_NEAR(g.latitude_deg, 52.08, 0.02);
  EXPECT_NEAR(g.longitude_deg, 4.31, 0.02);
  const nlohmann::json j = frame->to_json();
  EXPECT_FALSE(j.at("ellipsoidal_heights_available").get<bool>());
  EXPECT_TRUE(j.at("origin").at("wgs84").at("h").is_null());
}

TEST(GeodeticFrame, FramesRebuildFromTheirJson) {
  const auto frame = make_crs_frame(crs(2056, Vec3d(2'600'000, 1'200'000, 0)), "egm96");
  const auto back = frame_from_json(frame->to_json());
  for (const Vec3d& p : {Vec3d(0, 0, 500), Vec3d(9000, -4000, 1200)}) {
    const Geodetic a = frame->to_geodetic(p), b = back->to_geodetic(p);
    EXPECT_DOUBLE_EQ(a.latitude_deg, b.latitude_deg);
    EXPECT_DOUBLE_EQ(a.longitude_deg, b.longitude_deg);
    EXPECT_DOUBLE_EQ(a.height_m, b.height_m);
  }
  const auto plane = make_tangent_plane_frame(GeodeticOrigin{47.3769, 8.5417, 408.0}, "auto");
  const auto plane_back = frame_from_json(plane->to_json());
  EXPECT_DOUBLE_EQ(plane->to_geodetic(Vec3d(100, 200, 30)).latitude_deg,
                   plane_back->to_geodetic(Vec3d(100, 200, 30)).latitude_deg);
}

TEST(GeodeticFrame, TangentPlaneHeadingsFollowTheMeridians) {
  const auto frame = make_tangent_plane_frame(GeodeticOrigin{60.0, 10.0, 100.0}, "auto");
  EXPECT_NEAR(frame->true_heading_deg(Vec3d::Zero(), 0.0), 0.0, 1e-6);
  // 10 km east, that point's meridian leans toward the pole west of it: the local +y axis points
  // east of its true north by about Δλ·sin φ (0.155°).
  const double dlon = frame->to_geodetic(Vec3d(10'000, 0, 0)).longitude_deg - 10.0;
  EXPECT_NEAR(frame->true_heading_deg(Vec3d(10'000, 0, 0), 0.0), dlon * std::sin(M_PI / 3), 2e-3);
  EXPECT_NEAR(frame->true_heading_deg(Vec3d(-10'000, 0, 0), 0.0), 360.0 - dlon * std::sin(M_PI / 3), 2e-3);
  // h given in EGM96: the origin's ellipsoidal height is h + N.
  const auto egm = make_tangent_plane_frame(GeodeticOrigin{60.0, 10.0, 100.0}, "egm96");
  EXPECT_NEAR(egm->orthometric_height(Vec3d::Zero()), 100.0, 1e-6);
  EXPECT_GT(std::abs(egm->to_geodetic(Vec3d::Zero()).height_m - 100.0), 10.0);
}

TEST(GeodeticFrame, BadCrsAndDatumsGetClearErrors) {
  EXPECT_THROW(make_crs_frame(crs(4326, Vec3d::Zero()), "auto"), InputError);  // degrees
  proxy::Georeference nonsense;
  nonsense.crs_name = "EPSG:999999";
  EXPECT_THROW(make_crs_frame(nonsense, "auto"), InputError);
  EXPECT_THROW(check_vertical_datum("msl"), ConfigError);
  EXPECT_THROW(make_crs_frame(crs(32631, kUtm31At7p5E), "EPSG:32631"), ConfigError);  // not vertical
  EXPECT_NO_THROW(check_vertical_datum("EPSG:5709"));
  try {
    MissionOptions::from_config(parse_yaml_string("vertical_datum: sea\n", "m.yaml"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml:1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace reconplan
