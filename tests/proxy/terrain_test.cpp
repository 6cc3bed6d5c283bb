// Real-world inputs (issue 16): a steep GDAL-written DSM with single-pixel maxima the median
// filter removes, a CityJSON model with vegetation and furniture, observable samples and the area
// of interest. Distances are checked by brute force against the raw data (the pixels written, the
// boxes of the model), not through the airspace code.
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <random>

#include <gtest/gtest.h>

#include "reconplan/airspace/min_distance_airspace.h"
#include "reconplan/geometry/samples.h"
#include "reconplan/geometry/samples_observable.h"
#include "reconplan/proxy/proxy_builder.h"
#include "test_helpers.h"

namespace reconplan::proxy {
namespace {

constexpr int kW = 60, kH = 50;
constexpr double kPixel = 1.0, kX0 = 500000.0, kY0 = 5000050.0;  // UTM 32N, northings of 5e6 m

/// A valley side: 1.5 m rise per metre eastwards (56° slope, 88 m of relief), a terrace, and
/// spikes (masts) of one pixel that a 3×3 median removes.
std::vector<float> steep_dsm() {
  std::vector<float> z(kW * kH);
  for (int row = 0; row < kH; ++row)
    for (int col = 0; col < kW; ++col) z[row * kW + col] = static_cast<float>(col < 40 ? 1.5 * col + 100 : 160 + 100);
  for (auto [col, row] : {std::pair{10, 10}, {25, 30}, {45, 20}, {30, 5}}) z[row * kW + col] += 20.0f;
  return z;
}

std::filesystem::path write_dsm(const testing::ScratchDir& dir, const std::vector<float>& z) {
  GDALAllRegister();
  const std::filesystem::path path = dir.file("steep.tif");
  GDALDataset* ds = GetGDALDriverManager()->GetDriverByName("GTiff")->Create(path.string().c_str(), kW, kH, 1,
                                                                               GDT_Float32, nullptr);
  double gt[6] = {kX0, kPixel, 0.0, kY0, 0.0, -kPixel};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(32632);
  ds->SetSpatialRef(&srs);
  EXPECT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, kW, kH, const_cast<float*>(z.data()), kW, kH, GDT_Float32, 0, 0),
            CE_None);
  GDALClose(ds);
  return path;
}

/// Distance from a local point to the raw DSM: each pixel the top square of its column.
double distance_to_raw_dsm(const std::vector<float>& z, const Vec3d& origin, const Vec3d& local) {
  const Vec3d p = local + origin;
  double best = 1e300;
  for (int row = 0; row < kH; ++row)
    for (int col = 0; col < kW; ++col) {
      const double x0 = kX0 + col * kPixel, y1 = kY0 - row * kPixel;
      const double dx = std::max({x0 - p.x(), 0.0, p.x() - (x0 + kPixel)});
      const double dy = std::max({(y1 - kPixel) - p.y(), 0.0, p.y() - y1});
      const double dz = std::max(0.0, p.z() - z[row * kW + col]);
      best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  return best;
}

TEST(Terrain, SteepDsmAirspaceKeepsItsDistanceToTheUnfilteredPixels) {
  testing::ScratchDir dir;
  const std::vector<float> z = steep_dsm();
  ProxyOptions o;
  o.source = ProxySource::Dsm;
  o.path = write_dsm(dir, z);
  const Proxy proxy = build_proxy(o);
  ASSERT_FALSE(proxy.obstacles.empty()) << "the median filter removed the spikes: the airspace must keep them";
  EXPECT_LT(proxy.height_map.height_range().second, 260.5f + 20.0f);
  MinDistanceAirspaceOptions air;
  air.ground_window_m = 10;
  const MinDistanceAirspace airspace(proxy.obstacle_mesh(), air, proxy.ground);
  // Floor and ceiling follow the ground below: on the slope at column 20 (ground ≈ 130 m) a drone
  // may fly 100 m above it, which is above the lowest point + 120 m.
  const Vec2d slope_xy = (Vec3d(kX0 + 20.5, kY0 - 25.5, 0) - proxy.georeference.origin).head<2>();
  const double g = airspace.ground_height(slope_xy);
  EXPECT_NEAR(g, 130.0, 8.0);
  EXPECT_TRUE(airspace.is_safe(Vec3d(slope_xy.x(), slope_xy.y(), g + 100)));
  EXPECT_FALSE(airspace.is_safe(Vec3d(slope_xy.x(), slope_xy.y(), g + 121)));

  std::mt19937 rng(5);
  const Box3d b = airspace.bounds();
  std::uniform_real_distribution<double> ux(b.min().x(), b.max().x()), uy(b.min().y(), b.max().y()),
      uz(b.min().z(), b.min().z() + 60);
  int safe_points = 0, safe_segments = 0;
  for (int k = 0; k < 600; ++k) {
    const Vec3d p(ux(rng), uy(rng), uz(rng));
    if (!airspace.is_safe(p)) continue;
    ++safe_points;
    ASSERT_GE(distance_to_raw_dsm(z, proxy.georeference.origin, p), air.min_distance_m - 1e-6) << p.transpose();
    const Vec3d q = p + Vec3d(ux(rng) - p.x(), uy(rng) - p.y(), 0).normalized() * 8.0;
    if (!airspace.is_segment_safe(p, q)) continue;
    ++safe_segments;
    for (int s = 0; s <= 32; ++s) {
      const Vec3d m = p + (q - p) * (s / 32.0);
      ASSERT_GE(distance_to_raw_dsm(z, proxy.georeference.origin, m), air.min_distance_m - 1e-6) << m.transpose();
    }
  }
  EXPECT_GT(safe_points, 50);
  EXPECT_GT(safe_segments, 10);
}

// A building (10 × 10 × 12 m), a tree (PlantCover 4 × 4 × 16 m), a bench (CityFurniture) and a
// generic object, in RD New coordinates.
std::string city_model() {
  struct Box { const char* id; const char* type; double x, y, sx, sy, h; };
  const Box boxes[] = {{"b", "Building", 0, 0, 10, 10, 12}, {"t", "PlantCover", 20, 0, 4, 4, 16},
                       {"f", "CityFurniture", 0, 20, 2, 1, 1}, {"g", "GenericCityObject", 20, 20, 3, 3, 14}};
  std::string vertices, objects;
  int base = 0;
  for (const Box& b : boxes) {
    const double xs[4] = {b.x, b.x + b.sx, b.x + b.sx, b.x}, ys[4] = {b.y, b.y, b.y + b.sy, b.y + b.sy};
    for (int level = 0; level < 2; ++level)
      for (int k = 0; k < 4; ++k)
        vertices += std::string(vertices.empty() ? "" : ",") + "[" + std::to_string(155000 + xs[k]) + "," +
                    std::to_string(463000 + ys[k]) + "," + std::to_string(level ? b.h : 0.0) + "]";
    auto v = [&](int k) { return std::to_string(base + k); };
    const std::string solid = "[[[[" + v(0) + "," + v(3) + "," + v(2) + "," + v(1) + "]],[[" + v(4) + "," + v(5) + "," +
                              v(6) + "," + v(7) + "]],[[" + v(0) + "," + v(1) + "," + v(5) + "," + v(4) + "]],[[" + v(1) +
                              "," + v(2) + "," + v(6) + "," + v(5) + "]],[[" + v(2) + "," + v(3) + "," + v(7) + "," + v(6) +
                              "]],[[" + v(3) + "," + v(0) + "," + v(4) + "," + v(7) + "]]]]";
    objects += std::string(objects.empty() ? "" : ",") + "\"" + b.id + "\": {\"type\": \"" + b.type +
               "\", \"geometry\": [{\"type\": \"Solid\", \"lod\": \"1\", \"boundaries\": " + solid + "}]}";
    base += 8;
  }
  return R"({"type": "CityJSON", "version": "2.0", "metadata": {"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/28992"},
             "CityObjects": {)" + objects + "}, \"vertices\": [" + vertices + "]}";
}

TEST(Terrain, EveryCityObjectIsAnObstacleAndOnlyTargetsAreSampled) {
  testing::ScratchDir dir;
  ProxyOptions o;
  o.source = ProxySource::CityJson;
  o.path = dir.write("city.json", city_model());
  const Proxy proxy = build_proxy(o);
  const auto& by_type = proxy.statistics["cityjson"]["objects_by_type"];
  EXPECT_EQ(by_type["Building"], 1);
  EXPECT_EQ(by_type["PlantCover"], 1);
  EXPECT_EQ(by_type["CityFurniture"], 1);
  EXPECT_EQ(by_type["GenericCityObject"], 1);
  ASSERT_EQ(proxy.target_triangles.size(), proxy.mesh.num_triangles());
  EXPECT_EQ(std::count(proxy.target_triangles.begin(), proxy.target_triangles.end(), 1), 12);  // the building's box

  // The tree and the generic object are avoided: a point 1 m beside the tree is unsafe, and a
  // drone anywhere safe keeps 2.5 m from every box (brute force on the boxes written).
  const MinDistanceAirspace airspace(proxy.obstacle_mesh(), MinDistanceAirspaceOptions{}, proxy.ground);
  const Vec3d o_local = proxy.georeference.origin;
  auto local = [&](double x, double y, double z) -> Vec3d { return Vec3d(155000 + x, 463000 + y, z) - o_local; };
  EXPECT_FALSE(airspace.is_safe(local(25, 2, 10)));
  EXPECT_FALSE(airspace.is_safe(local(24.5, 24.5, 10)));
  struct Box { double x, y, sx, sy, h; };
  const Box boxes[] = {{0, 0, 10, 10, 12}, {20, 0, 4, 4, 16}, {0, 20, 2, 1, 1}, {20, 20, 3, 3, 14}};
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uxy(-12, 35), uz(0, 25);
  int safe = 0;
  for (int k = 0; k < 3000; ++k) {
    const double x = uxy(rng), y = uxy(rng), zz = uz(rng);
    if (!airspace.is_safe(local(x, y, zz))) continue;
    ++safe;
    for (const Box& b : boxes) {
      const double dx = std::max({b.x - x, 0.0, x - (b.x + b.sx)}), dy = std::max({b.y - y, 0.0, y - (b.y + b.sy)});
      const double dz = std::max({0.0 - zz, 0.0, zz - b.h});
      ASSERT_GE(std::sqrt(dx * dx + dy * dy + dz * dz), 2.5 - 1e-6) << x << " " << y << " " << zz;
    }
  }
  EXPECT_GT(safe, 300);

  // Only the building is sampled, and only where a camera can see it: not its bottom face,
  // which stands on the ground plane.
  const SampleSelection selection{&proxy.target_triangles, {}, {}};
  SampleSet samples = sample_surface(proxy.mesh, 4.0, 1, selection);
  EXPECT_NEAR(samples.size(), 4.0 * (2 * 100 + 4 * 120), 40);
  for (std::size_t k = 0; k < samples.size(); ++k) ASSERT_EQ(proxy.target_triangles[samples.triangles[k]], 1);
  const UnobservableSamples hidden = remove_unobservable_samples(samples, proxy.mesh);
  EXPECT_NEAR(hidden.removed_area_m2, 100.0, 10.0);  // the bottom face
  for (std::size_t k = 0; k < samples.size(); ++k) EXPECT_GT(samples.normals[k].z(), -0.5f);
}

TEST(Terrain, GroundUnderABuildingIsNotSampled) {
  // A 10 × 10 box on a 30 × 30 plane: of the 900 m² of plane, 100 m² are covered.
  SampleSet samples = sample_surface(testing::box_on_plane(10, 10, 6, 30), 4.0, 3);
  const UnobservableSamples hidden = remove_unobservable_samples(samples, testing::box_on_plane(10, 10, 6, 30));
  EXPECT_NEAR(hidden.removed_area_m2, 200.0, 12.0);  // the plane under the box and the box's bottom
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const Vec3f& p = samples.positions[k];
    const bool under = std::abs(p.x()) < 4.9f && std::abs(p.y()) < 4.9f && p.z() < 0.01f;
    ASSERT_FALSE(under) << p.transpose();
  }
}

TEST(Terrain, AreaOfInterestInLongitudeLatitude) {
  testing::ScratchDir dir;
  Georeference geo;
  geo.epsg = 32632;
  geo.origin = Vec3d(500000, 5000000, 0);
  // PROJ's cs2cs (independent of the reader): `echo "45.1 9" | cs2cs EPSG:4326 EPSG:32632` gives
  // 500000.00 4994059.23; a small square around that point, 0.001° a side (78.7 m × 111.1 m).
  const std::string square = R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {},
      "geometry": {"type": "Polygon", "coordinates": [[[8.9995, 45.0995], [9.0005, 45.0995], [9.0005, 45.1005],
                                                       [8.9995, 45.1005], [8.9995, 45.0995]]]}}]})";
  const AreaOfInterest area = read_area_of_interest(dir.write("aoi.geojson", square), geo);
  ASSERT_EQ(area.size(), 1u);
  const Vec2d centre = Vec2d(500000.0, 4994059.23) - geo.origin.head<2>();
  EXPECT_TRUE(area.contains(centre));
  EXPECT_FALSE(area.contains(centre + Vec2d(60, 0)));  // 0.0005° of longitude is 39 m here
  EXPECT_NEAR(area.area_m2(), 78.68 * 111.1, 100.0);
  // In the input's coordinates it is taken as is.
  const std::string utm = R"({"type": "Polygon", "coordinates": [[[500010, 5000010], [500030, 5000010], [500030, 5000030], [500010, 5000030]]]})";
  const AreaOfInterest local = read_area_of_interest(dir.write("utm.geojson", utm), geo);
  EXPECT_TRUE(local.contains(Vec2d(20, 20)));
  EXPECT_FALSE(local.contains(Vec2d(5, 20)));
  geo.epsg = 0;
  EXPECT_THROW(read_area_of_interest(dir.write("aoi2.geojson", square), geo), InputError);
}

// Each wrong shape is an InputError naming the file: before, a number like 1e400 (json
// out_of_range, not a parse_error) and a "type" that is not a string escaped as internal errors,
// and nested collections recursed without bound.
TEST(Terrain, MalformedAreasOfInterestAreInputErrorsNamingTheFile) {
  testing::ScratchDir dir;
  std::string deep = R"({"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 1]]]})";
  for (int i = 0; i < 200; ++i) deep = R"({"type": "GeometryCollection", "geometries": [)" + deep + "]}";
  const std::vector<std::string> bad = {
      R"({"type": "Polygon", "coordinates": [[[0, 0], [1e400, 0], [0, 1]]]})",
      R"({"type": 5, "coordinates": []})",
      R"({"type": "Feature", "geometry": {"type": ["Polygon"]}})",
      R"({"type": "Polygon", "coordinates": [5]})",
      R"({"type": "Polygon", "coordinates": []})",
      R"({"type": "Polygon", "coordinates": [[[0, 0], [1, 0]]]})",
      R"({"type": "FeatureCollection", "features": []})",
      deep,
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const auto path = dir.write("bad" + std::to_string(i) + ".geojson", bad[i]);
    try {
      read_area_of_interest(path, Georeference());
      ADD_FAILURE() << "accepted: " << bad[i].substr(0, 80);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace reconplan::proxy
