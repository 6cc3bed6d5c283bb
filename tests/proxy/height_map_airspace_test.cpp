// The height-map airspace against brute force: the minimum-distance property, the clearance
// lower bound, exact segment tests, ceiling, bounds and geofences.
#include <random>

#include <gtest/gtest.h>

#include "reconplan/proxy/height_map_airspace.h"
#include "test_helpers.h"

namespace reconplan::proxy {
namespace {

HeightMap random_city(std::uint32_t seed) {
  std::mt19937 rng(seed);
  HeightMap m(60, 50, 0.4, Vec2d(-12, -10), 0.0f);
  for (int b = 0; b < 8; ++b) {
    const int i0 = rng() % 52, j0 = rng() % 42, w = 2 + rng() % 8, h = 2 + rng() % 8;
    const float z = 3.0f + static_cast<float>(rng() % 150) / 10.0f;
    for (int j = j0; j < std::min(m.height, j0 + h); ++j)
      for (int i = i0; i < std::min(m.width, i0 + w); ++i) m.at(i, j) = z;
  }
  return m;
}

HeightMapAirspaceOptions options_for_test() {
  HeightMapAirspaceOptions o;
  o.min_distance_m = 2.5;
  o.ceiling_above_ground_m = 40;
  o.floor_above_ground_m = 0;
  o.bounds_margin_m = 2;
  o.ground_window_m = 10;
  return o;
}

TEST(HeightMapAirspace, NoSafePointIsCloserThanTheMinimumDistance) {
  const HeightMap surface = random_city(1);
  const HeightMapAirspace air(surface, options_for_test());
  const Box3d box = air.bounds();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> ux(box.min().x(), box.max().x()), uy(box.min().y(), box.max().y()),
      uz(-1.0, 30.0);
  int safe = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3d p(ux(rng), uy(rng), uz(rng));
    if (!air.is_safe(p)) continue;
    ++safe;
    ASSERT_GE(testing::distance_to_height_field(surface, p), 2.5 - 1e-5) << p.transpose();
  }
  EXPECT_GT(safe, 1000);  // the test must exercise safe points
}

TEST(HeightMapAirspace, ClearanceIsALowerBoundOnTheDistanceToUnsafePoints) {
  const HeightMap surface = random_city(3);
  const HeightMapAirspace air(surface, options_for_test());
  const Box3d box = air.bounds();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> ux(box.min().x(), box.max().x()), uy(box.min().y(), box.max().y()),
      uz(0.0, 35.0), unit(-1.0, 1.0);
  int checked = 0;
  for (int k = 0; k < 600; ++k) {
    const Vec3d p(ux(rng), uy(rng), uz(rng));
    const double c = air.clearance(p);
    if (!air.is_safe(p)) {
      EXPECT_LE(c, 0.0);
      continue;
    }
    ASSERT_GE(c, 0.0);
    // Every point strictly within the clearance must be safe.
    for (int s = 0; s < 40; ++s) {
      Vec3d dir(unit(rng), unit(rng), unit(rng));
      if (dir.norm() < 1e-3) continue;
      const Vec3d q = p + dir.normalized() * c * 0.999 * std::abs(unit(rng));
      ASSERT_TRUE(air.is_safe(q)) << "p " << p.transpose() << " clearance " << c << " q " << q.transpose();
    }
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(HeightMapAirspace, ClearanceIsTightNearTheBoundary) {
  // Flat ground: the lowest safe height is exactly min_distance over it; a point 1 m above that
  // boundary, far from the box walls, has clearance 1 m.
  HeightMap flat(50, 50, 0.5, Vec2d(-12.5, -12.5), 0.0f);
  HeightMapAirspaceOptions o = options_for_test();
  o.bounds_margin_m = 0;
  const HeightMapAirspace air(flat, o);
  EXPECT_NEAR(air.clearance(Vec3d(0, 0, 3.5)), 1.0, 1e-4);
  EXPECT_NEAR(air.ground_height(Vec2d(0, 0)), 0.0, 1e-6);
  EXPECT_TRUE(air.is_safe(Vec3d(0, 0, 2.5 + 1e-3)));
  EXPECT_FALSE(air.is_safe(Vec3d(0, 0, 2.4)));
  EXPECT_FALSE(air.is_safe(Vec3d(0, 0, 40.5)));   // above the ceiling
  EXPECT_FALSE(air.is_safe(Vec3d(13, 0, 10)));    // outside the bounds
  EXPECT_NEAR(air.clearance(Vec3d(0, 0, 38)), 2.0, 1e-4);  // 2 m below the ceiling
}

TEST(HeightMapAirspace, SegmentTestsNeverCallAnUnsafeSegmentSafe) {
  const HeightMap surface = random_city(5);
  const HeightMapAirspace air(surface, options_for_test());
  const Box3d box = air.bounds();
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> ux(box.min().x(), box.max().x()), uy(box.min().y(), box.max().y()),
      uz(2.0, 25.0);
  int safe_segments = 0, unsafe_segments = 0;
  for (int k = 0; k < 1500; ++k) {
    const Vec3d a(ux(rng), uy(rng), uz(rng));
    const Vec3d b = (k % 3 == 0) ? Vec3d(a.x(), a.y(), uz(rng)) : Vec3d(ux(rng), uy(rng), uz(rng));
    const bool claimed = air.is_segment_safe(a, b);
    bool sampled = true;
    for (int s = 0; s <= 400 && sampled; ++s) sampled = air.is_safe(a + (b - a) * (s / 400.0));
    if (claimed) {
      ASSERT_TRUE(sampled) << a.transpose() << " -> " << b.transpose();
      ++safe_segments;
    } else if (!sampled) {
      ++unsafe_segments;
    }
  }
  EXPECT_GT(safe_segments, 50);
  EXPECT_GT(unsafe_segments, 50);
}

TEST(HeightMapAirspace, GeofencesIncludeAndExclude) {
  HeightMap flat(40, 40, 0.5, Vec2d(-10, -10), 0.0f);
  Geofence fence;
  fence.include.push_back({Vec2d(-8, -8), Vec2d(8, -8), Vec2d(8, 8), Vec2d(-8, 8)});
  fence.exclude.push_back({Vec2d(-2, -2), Vec2d(2, -2), Vec2d(2, 2), Vec2d(-2, 2)});
  HeightMapAirspaceOptions o = options_for_test();
  o.bounds_margin_m = 0;
  const HeightMapAirspace air(flat, o, fence);
  EXPECT_TRUE(air.is_safe(Vec3d(5, 0, 10)));
  EXPECT_FALSE(air.is_safe(Vec3d(0, 0, 10)));  // inside the no-fly zone
  EXPECT_FALSE(air.is_safe(Vec3d(9, 0, 10)));  // outside the inclusion polygon
  EXPECT_NEAR(air.clearance(Vec3d(5, 0, 10)), 3.0, 1e-6);  // to the exclusion polygon and the fence
  EXPECT_FALSE(air.is_segment_safe(Vec3d(-5, 0, 10), Vec3d(5, 0, 10)));  // crosses the no-fly zone
  EXPECT_TRUE(air.is_segment_safe(Vec3d(-5, 4, 10), Vec3d(5, 4, 10)));
  EXPECT_FALSE(air.is_segment_safe(Vec3d(5, 4, 10), Vec3d(9.5, 4, 10)));
}

TEST(Geofence, ReadsGeoJsonInTheInputCoordinates) {
  testing::ScratchDir dir;
  Georeference geo;
  geo.origin = Vec3d(1000, 2000, 0);
  const auto path = dir.write("fence.geojson", R"({"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {"kind": "include"},
       "geometry": {"type": "Polygon", "coordinates": [[[990, 1990], [1010, 1990], [1010, 2010], [990, 2010], [990, 1990]],
                                                        [[998, 1998], [1002, 1998], [1002, 2002], [998, 2002], [998, 1998]]]}},
      {"type": "Feature", "properties": {"kind": "exclude"},
       "geometry": {"type": "MultiPolygon", "coordinates": [[[[1005, 2005], [1008, 2005], [1008, 2008], [1005, 2008]]]]}}]})");
  const Geofence fence = read_geofence(path, geo);
  ASSERT_EQ(fence.include.size(), 1u);
  ASSERT_EQ(fence.exclude.size(), 2u);  // the hole of the inclusion polygon and the no-fly zone
  EXPECT_TRUE(fence.allows(Vec2d(-5, -5)));
  EXPECT_FALSE(fence.allows(Vec2d(0, 0)));     // in the hole
  EXPECT_FALSE(fence.allows(Vec2d(6, 6)));     // in the no-fly zone
  EXPECT_FALSE(fence.allows(Vec2d(11, 0)));    // outside
  EXPECT_THROW(read_geofence(dir.write("bad.geojson", R"({"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[[0,0],[1,0],[0,1]]]}}]})"), geo),
               InputError);
}

// Each shape a GeoJSON editor or a typo can produce ends in an InputError that names the file
// (before the fix, a Polygon without "coordinates" escaped as a json::out_of_range: "internal error").
TEST(Geofence, MalformedShapesAreInputErrorsNamingTheFile) {
  testing::ScratchDir dir;
  const std::string inc = R"("properties": {"kind": "include"})";
  const std::string ring = "[[0,0],[1,0],[0,1]]";
  const std::vector<std::string> bad = {
      "[]",
      "5",
      R"({"type": "FeatureCollection"})",
      R"({"type": "FeatureCollection", "features": {}})",
      R"({"type": 7, "features": []})",
      R"({"type": "FeatureCollection", "features": [5]})",
      R"({"type": "FeatureCollection", "features": [{"properties": {"kind": 1}}]})",
      R"({"type": "FeatureCollection", "features": [{)" + inc + "}]}",
      R"({"type": "FeatureCollection", "features": [{)" + inc + R"(, "geometry": "Polygon"}]})",
      R"({"type": "FeatureCollection", "features": [{)" + inc + R"(, "geometry": {"type": ["Polygon"]}}]})",
      R"({"type": "FeatureCollection", "features": [{)" + inc + R"(, "geometry": {"type": "Polygon"}}]})",
      R"({"type": "FeatureCollection", "features": [{)" + inc + R"(, "geometry": {"type": "Polygon", "coordinates": 5}}]})",
      R"({"type": "FeatureCollection", "features": [{)" + inc + R"(, "geometry": {"type": "Polygon", "coordinates": []}}]})",
      R"({"type": "FeatureCollection", "features": [{)" + inc + R"(, "geometry": {"type": "Polygon", "coordinates": [5]}}]})",
      R"({"type": "FeatureCollection", "features": [{)" + inc + R"(, "geometry": {"type": "Polygon", "coordinates": [{"a": 1}]}}]})",
      R"({"type": "FeatureCollection", "features": [{)" + inc + R"(, "geometry": {"type": "MultiPolygon", "coordinates": [5]}}]})",
      R"({"type": "FeatureCollection", "features": [{)" + inc + R"(, "geometry": {"type": "MultiPolygon", "coordinates": [)" + ring + "]}}]}",
      R"({"type": "FeatureCollection", "features": [{)" + inc + R"(, "geometry": {"type": "Polygon", "coordinates": [[[0,0],[1,0]]]}}]})",
      R"({"type": "FeatureCollection", "features": [{)" + inc + R"(, "geometry": {"type": "Polygon", "coordinates": [[[0,0],[1,"x"],[0,1]]]}}]})",
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const auto path = dir.write("bad" + std::to_string(i) + ".geojson", bad[i]);
    try {
      read_geofence(path, Georeference());
      ADD_FAILURE() << "accepted: " << bad[i];
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  }
  const auto good = dir.write("good.geojson", R"({"type": "FeatureCollection", "features": [{)" + inc +
                                                  R"(, "geometry": {"type": "MultiPolygon", "coordinates": [[)" + ring + "]]}}]}");
  EXPECT_EQ(read_geofence(good, Georeference()).include.size(), 1u);
}

TEST(HeightMapAirspace, BoundaryMeshIsClosedAndAboveTheProxy) {
  const HeightMap surface = random_city(7);
  const HeightMapAirspace air(surface, options_for_test());
  const TriangleMesh mesh = air.boundary_mesh();
  EXPECT_TRUE(is_watertight(mesh));
  EXPECT_GE(bounding_box(mesh).max().z(), surface.height_range().second + 2.5f - 1e-4f);
}

TEST(HeightMapAirspace, RejectsBadOptions) {
  HeightMap flat(4, 4, 1.0, Vec2d::Zero(), 0.0f);
  HeightMapAirspaceOptions o = options_for_test();
  o.floor_above_ground_m = 50;  // above the ceiling
  EXPECT_THROW(HeightMapAirspace(flat, o), ConfigError);
  EXPECT_THROW(HeightMapAirspace(HeightMap(), options_for_test()), InputError);
}

}  // namespace
}  // namespace reconplan::proxy
