// Ground models from terrain in the data (issue 16): a CityJSON TINRelief and the ground class of a
// LAS cloud give the ground below the drone directly, under the buildings too; a take-off ceiling
// caps the airspace at a height above the take-off ground. Expected heights come from the planes
// the test data were made of, not from the code under test.
#include <gtest/gtest.h>

#include "../io/las_writer.h"
#include "reconplan/airspace/ground_sources.h"
#include "reconplan/airspace/min_distance_airspace.h"
#include "reconplan/airspace/takeoff_ceiling.h"
#include "reconplan/proxy/proxy_builder.h"
#include "test_helpers.h"

namespace reconplan::proxy {
namespace {

constexpr double kX0 = 431000.0, kY0 = 5123000.0;  // UTM 32N: northings of 5e6 m

/// Terrain z = 200 + 0.4·x over x, y in [0, 200] (local to kX0, kY0), as a two-triangle TIN, and a
/// 20 × 20 × 15 m building standing on it at (100, 100).
std::string sloped_city() {
  auto terrain = [](double x) { return 200.0 + 0.4 * x; };
  std::string v;
  auto vertex = [&](double x, double y, double z) {
    v += (v.empty() ? "" : ",") + ("[" + std::to_string(kX0 + x) + "," + std::to_string(kY0 + y) + "," +
                                   std::to_string(z) + "]");
  };
  vertex(0, 0, terrain(0));
  vertex(200, 0, terrain(200));
  vertex(200, 200, terrain(200));
  vertex(0, 200, terrain(0));
  const double base = terrain(100), top = base + 15;
  for (double z : {base, top}) {
    vertex(100, 100, z);
    vertex(120, 100, z);
    vertex(120, 120, z);
    vertex(100, 120, z);
  }
  return R"({"type": "CityJSON", "version": "2.0", "metadata": {"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/32632"},
    "CityObjects": {
      "t": {"type": "TINRelief", "geometry": [{"type": "CompositeSurface", "lod": "1", "boundaries": [[[0, 1, 2]], [[0, 2, 3]]]}]},
      "b": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1", "boundaries":
        [[[[4, 7, 6, 5]], [[8, 9, 10, 11]], [[4, 5, 9, 8]], [[5, 6, 10, 9]], [[6, 7, 11, 10]], [[7, 4, 8, 11]]]]}]}},
    "vertices": [)" + v + "]}";
}

TEST(GroundSources, CityJsonTinReliefIsTheGroundUnderBuildingsToo) {
  testing::ScratchDir dir;
  ProxyOptions o;
  o.source = ProxySource::CityJson;
  o.path = dir.write("slope.city.json", sloped_city());
  const Proxy proxy = build_proxy(o);
  ASSERT_FALSE(proxy.ground.empty());
  EXPECT_NE(proxy.ground.source.find("TINRelief"), std::string::npos) << proxy.ground.source;
  const Vec3d origin = proxy.georeference.origin;
  for (const auto& [x, y] : {std::pair{10.0, 10.0}, {110.0, 110.0}, {190.0, 50.0}, {60.0, 170.0}}) {
    const Vec2d local = (Vec3d(kX0 + x, kY0 + y, 0) - origin).head<2>();
    EXPECT_NEAR(proxy.ground.height_at(local) + origin.z(), 200.0 + 0.4 * x, 0.02) << x << ", " << y;
  }
  // Beyond the TIN (the synthetic ground plane's margin) the terrain continues at its edge's height.
  const Vec2d west = (Vec3d(kX0 - 8, kY0 + 100, 0) - origin).head<2>();
  EXPECT_NEAR(proxy.ground.height_at(west) + origin.z(), 200.0, 0.5);
}

TEST(GroundSources, LasGroundClassIsTheGround) {
  testing::ScratchDir dir;
  // Ground (class 2) on z = 50 + 0.3·x every 0.5 m, except under a 30 × 30 m roof (class 6) 20 m up.
  std::vector<test::LasPoint> points;
  for (double y = 0; y <= 100; y += 0.5)
    for (double x = 0; x <= 100; x += 0.5) {
      const bool roof = x >= 40 && x < 70 && y >= 40 && y < 70;
      const double z = 50 + 0.3 * x + (roof ? 20.0 : 0.0);
      points.push_back({kX0 + x, kY0 + y, z, roof ? 6 : 2});
    }
  test::LasSpec spec;
  spec.offset_x = kX0;
  spec.offset_y = kY0;
  ProxyOptions o;
  o.source = ProxySource::PointCloud;
  o.path = dir.write("site.las", test::make_las(spec, points));
  const Proxy proxy = build_proxy(o);
  ASSERT_FALSE(proxy.ground.empty());
  EXPECT_NE(proxy.ground.source.find("ground class"), std::string::npos) << proxy.ground.source;
  const Vec3d origin = proxy.georeference.origin;
  // The lowest point per 2 m node cell: at most half a cell of slope below the plane, never above.
  for (double x : {5.0, 20.0, 35.0, 80.0, 95.0}) {
    const Vec2d local = (Vec3d(kX0 + x, kY0 + 20, 0) - origin).head<2>();
    const double z = proxy.ground.height_at(local) + origin.z(), plane = 50 + 0.3 * x;
    EXPECT_LE(z, plane + 1e-3) << x;
    EXPECT_GE(z, plane - 0.3 * 1.0 - 1e-3) << x;
  }
  // Under the roof there is no ground point: the nearest ground node's height, not the roof's.
  const Vec2d under = (Vec3d(kX0 + 55, kY0 + 55, 0) - origin).head<2>();
  EXPECT_LT(proxy.ground.height_at(under) + origin.z(), 50 + 0.3 * 70 + 0.5);
  EXPECT_GT(proxy.ground.height_at(under) + origin.z(), 50 + 0.3 * 40 - 0.5);
}

TEST(GroundSources, TrianglesOutsideTheirFootprintFillFromTheNearestNode) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 10}, {10, 0, 20}, {0, 10, 10}};
  mesh.triangles = {{0, 1, 2}};
  const GroundGrid g = ground_from_triangles(mesh, {0}, Vec2d(0, 0), Vec2d(20, 20), 1.0, "test");
  ASSERT_EQ(g.nx, 21);
  EXPECT_NEAR(g.at(4, 3), 14.0f, 1e-5);   // on the plane z = 10 + x
  EXPECT_NEAR(g.at(20, 0), 20.0f, 1e-5);  // east of the triangle: its corner (10, 0)
  for (float h : g.heights) EXPECT_TRUE(std::isfinite(h));
  EXPECT_TRUE(ground_from_triangles(mesh, {}, Vec2d(0, 0), Vec2d(20, 20), 1.0, "none").empty());
}

TEST(GroundSources, TakeoffCeilingCapsTheAirspaceAboveTheTakeoffGround) {
  // A 400 m wide slope rising 0.25 m per metre (100 m of relief), no buildings.
  TriangleMesh slope;
  slope.vertices = {{0, 0, 0}, {400, 0, 100}, {400, 400, 100}, {0, 400, 0}};
  slope.triangles = {{0, 1, 2}, {0, 2, 3}};
  MinDistanceAirspaceOptions options;
  options.ground_window_m = 0;
  auto inner = std::make_unique<MinDistanceAirspace>(slope, options);
  const double takeoff_ground = inner->ground_height(Vec2d(10, 200));
  ASSERT_NEAR(takeoff_ground, 2.5, 0.5);
  const TakeoffCeilingAirspace capped(std::move(inner), takeoff_ground, 120.0);
  // Up the slope the 120 m above the ground below would allow z = 100 + 115; the take-off rule
  // ends at takeoff_ground + 120.
  const double cap = takeoff_ground + 120.0;
  EXPECT_TRUE(capped.is_safe(Vec3d(390, 200, cap - 1.0)));
  EXPECT_FALSE(capped.is_safe(Vec3d(390, 200, cap + 1.0)));
  EXPECT_LE(capped.clearance(Vec3d(390, 200, cap - 1.0)), 1.0 + 1e-9);
  EXPECT_FALSE(capped.is_segment_safe(Vec3d(200, 200, 80), Vec3d(390, 200, cap + 0.5)));
  EXPECT_TRUE(capped.is_segment_safe(Vec3d(200, 200, 80), Vec3d(390, 200, cap - 0.5)));
  EXPECT_LE(capped.bounds().max().z(), cap);
  EXPECT_GE(capped.statistics().value("takeoff_ceiling_z", 0.0), cap - 1e-9);
  // A cap below the whole airspace is an error that says what to change.
  auto low = std::make_unique<MinDistanceAirspace>(slope, options);
  try {
    TakeoffCeilingAirspace bad(std::move(low), -50.0, 10.0);
    FAIL() << "a ceiling below the airspace must be rejected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ceiling_above_takeoff_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace reconplan::proxy
