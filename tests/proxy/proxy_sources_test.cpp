// Proxies from every input: DSM rasters (with a GDAL round trip), point clouds, meshes and the
// simulated nadir capture; bad inputs each give one clear InputError.
#include <random>

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <gtest/gtest.h>

#include "../io/las_writer.h"
#include "reconplan/config/config_node.h"
#include "reconplan/io/mesh_io.h"
#include "reconplan/proxy/dsm_io.h"
#include "reconplan/proxy/proxy_builder.h"
#include "test_helpers.h"

namespace reconplan::proxy {
namespace {

/// Expects `f` to throw InputError whose message contains `fragment`.
template <typename F>
void expect_input_error(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "expected an InputError mentioning '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

/// A 20 × 16 DSM of 0.5 m pixels in UTM 32N: ground at 2 m, a 12 m building, one no-data pixel.
void write_test_geotiff(const std::filesystem::path& path, bool georeferenced) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(driver, nullptr);
  GDALDataset* ds = driver->Create(path.string().c_str(), 20, 16, 1, GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr);
  if (georeferenced) {
    double gt[6] = {500000.0, 0.5, 0.0, 5000008.0, 0.0, -0.5};
    ds->SetGeoTransform(gt);
    OGRSpatialReference srs;
    srs.importFromEPSG(32632);
    ds->SetSpatialRef(&srs);
  }
  std::vector<float> pixels(20 * 16, 2.0f);
  for (int row = 4; row < 10; ++row)
    for (int col = 6; col < 14; ++col) pixels[row * 20 + col] = 12.0f;
  pixels[15 * 20 + 0] = -9999.0f;
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(-9999.0);
  ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, 20, 16, pixels.data(), 20, 16, GDT_Float32, 0, 0), CE_None);
  GDALClose(ds);
}

ProxyOptions file_options(ProxySource source, const std::filesystem::path& path) {
  ProxyOptions o;
  o.source = source;
  o.path = path;
  return o;
}

TEST(DsmProxy, KeepsTheGeoreferenceAndTheHeights) {
  testing::ScratchDir dir;
  write_test_geotiff(dir.file("dsm.tif"), true);
  const Proxy p = build_proxy(file_options(ProxySource::Dsm, dir.file("dsm.tif")));
  EXPECT_EQ(p.georeference.epsg, 32632);
  EXPECT_NE(p.georeference.wkt.find("UTM zone 32N"), std::string::npos);
  // Extent 500000-500010 × 5000000-5000008: the origin is its rounded centre.
  EXPECT_DOUBLE_EQ(p.georeference.origin.x(), 500005.0);
  EXPECT_DOUBLE_EQ(p.georeference.origin.y(), 5000004.0);
  EXPECT_DOUBLE_EQ(p.height_map.cell_size, 0.5);
  EXPECT_EQ(p.height_map.width, 20);
  EXPECT_EQ(p.height_map.height, 16);
  // Pixel (col 10, row 6) is on the building; its centre in local coordinates:
  const Vec2d crs(500000.0 + 10.5 * 0.5, 5000008.0 - 6.5 * 0.5);
  const Vec2d local = crs - p.georeference.origin.head<2>();
  EXPECT_FLOAT_EQ(p.height_map.at(p.height_map.column_of(local.x()), p.height_map.row_of(local.y())), 12.0f);
  // The no-data pixel (south-west corner) was filled from its neighbours.
  EXPECT_FLOAT_EQ(p.height_map.at(0, 0), 2.0f);
  EXPECT_TRUE(is_watertight(p.mesh));
}

TEST(DsmProxy, WriterRoundTrips) {
  testing::ScratchDir dir;
  write_test_geotiff(dir.file("dsm.tif"), true);
  const Proxy p = build_proxy(file_options(ProxySource::Dsm, dir.file("dsm.tif")));
  write_dsm_geotiff(dir.file("out.tif"), p.height_map, p.georeference);
  const DsmRaster back = read_dsm(dir.file("out.tif"));
  EXPECT_EQ(back.georeference.epsg, 32632);
  EXPECT_EQ(back.width, p.height_map.width);
  EXPECT_DOUBLE_EQ(back.geotransform[0], 500000.0);
  EXPECT_DOUBLE_EQ(back.geotransform[3], 5000008.0);
  EXPECT_FLOAT_EQ(back.values[6 * 20 + 10], 12.0f);
}

TEST(DsmProxy, RejectsRastersWithoutGeoreference) {
  testing::ScratchDir dir;
  write_test_geotiff(dir.file("plain.tif"), false);
  expect_input_error([&] { build_proxy(file_options(ProxySource::Dsm, dir.file("plain.tif"))); }, "no georeference");
  expect_input_error([&] { build_proxy(file_options(ProxySource::Dsm, dir.write("not.tif", "hello"))); }, "not.tif");
}

TEST(DsmProxy, RejectsRastersAboveThePixelLimitBeforeReadingThem) {
  testing::ScratchDir dir;
  write_test_geotiff(dir.file("dsm.tif"), true);
  const DsmRaster whole = read_dsm(dir.file("dsm.tif"));
  const std::int64_t pixels = static_cast<std::int64_t>(whole.width) * whole.height;
  EXPECT_EQ(read_dsm(dir.file("dsm.tif"), pixels).values.size(), static_cast<std::size_t>(pixels));
  expect_input_error([&] { read_dsm(dir.file("dsm.tif"), pixels - 1); }, "max_cells");
  // fuzz_dsm's input from CI: 152 bytes that GDAL opens as a CTable2 grid of 151,587,081 ×
  // 825,241,648 cells (reserving a 6.5 GB line buffer it never fills); refused by its size.
  const std::string ctable = "CTABLE V2vsitar/\x02" "50000.0 5000001.0 0\n500000.5 0050001. 2\n0500000.0 5000\t/dev" +
                             std::string(23, '\t') + "I" + std::string(32, '\t') + "0001.0 -50.=000.5(4\n";
  ASSERT_EQ(ctable.size(), 152u);
  expect_input_error([&] { read_dsm(dir.write("grid.tif", ctable)); }, "max_cells");
}

/// A nadir-like cloud: 0.1 m grid over 20 × 20 m, a 6 × 6 × 5 m box in the middle, one outlier.
PointCloud box_cloud() {
  PointCloud c;
  for (int j = 0; j < 200; ++j)
    for (int i = 0; i < 200; ++i) {
      const float x = -10.0f + 0.1f * i + 0.05f, y = -10.0f + 0.1f * j + 0.05f;
      const bool roof = std::abs(x) < 3 && std::abs(y) < 3;
      c.positions.emplace_back(x, y, roof ? 5.0f : 0.0f);
    }
  c.positions[100 * 200 + 20].z() = 80.0f;  // a reconstruction outlier
  return c;
}

TEST(PointCloudProxy, BoxOnAPlane) {
  testing::ScratchDir dir;
  write_point_cloud_ply(dir.file("cloud.ply"), box_cloud());
  const Proxy p = build_proxy(file_options(ProxySource::PointCloud, dir.file("cloud.ply")));
  EXPECT_NEAR(p.statistics["gsd_m"].get<double>(), 0.1, 1e-3);
  EXPECT_NEAR(p.height_map.cell_size, 0.2, 1e-3);
  EXPECT_TRUE(is_watertight(p.mesh));
  // The outlier is filtered away; the roof stays.
  EXPECT_NEAR(bounding_box(p.mesh).max().z(), 5.0, 1e-4);
  EXPECT_FLOAT_EQ(p.height_map.at(p.height_map.column_of(0.0), p.height_map.row_of(0.0)), 5.0f);
  EXPECT_FLOAT_EQ(p.height_map.at(p.height_map.column_of(-8.0), p.height_map.row_of(8.0)), 0.0f);
  // Flat roof and ground merge: far fewer triangles than two per cell.
  EXPECT_LT(p.mesh.num_triangles(), p.statistics["triangles"]["unsimplified"].get<std::size_t>() / 5);
}

TEST(PointCloudProxy, BadCloudsGiveClearErrors) {
  testing::ScratchDir dir;
  write_point_cloud_ply(dir.file("empty.ply"), PointCloud{});
  EXPECT_THROW(build_proxy(file_options(ProxySource::PointCloud, dir.file("empty.ply"))), InputError);

  PointCloud nan;
  for (int k = 0; k < 10; ++k) nan.positions.emplace_back(Vec3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  write_point_cloud_ply(dir.file("nan.ply"), nan);
  expect_input_error([&] { build_proxy(file_options(ProxySource::PointCloud, dir.file("nan.ply"))); }, "finite");

  PointCloud line;  // a vertical pole: no horizontal extent
  for (int k = 0; k < 10; ++k) line.positions.emplace_back(1.0f, 2.0f, static_cast<float>(k));
  write_point_cloud_ply(dir.file("pole.ply"), line);
  expect_input_error([&] { build_proxy(file_options(ProxySource::PointCloud, dir.file("pole.ply"))); }, "no area");

  PointCloud row;  // a single scan line: extent along x only
  for (int k = 0; k < 10; ++k) row.positions.emplace_back(static_cast<float>(k), 2.0f, 1.0f);
  write_point_cloud_ply(dir.file("row.ply"), row);
  expect_input_error([&] { build_proxy(file_options(ProxySource::PointCloud, dir.file("row.ply"))); }, "no area");

  ProxyOptions huge = file_options(ProxySource::PointCloud, dir.file("row.ply"));
  write_point_cloud_ply(dir.file("cloud.ply"), box_cloud());
  huge.path = dir.file("cloud.ply");
  huge.cell_size_m = 0.001;
  huge.max_cells = 1'000'000;
  expect_input_error([&] { build_proxy(huge); }, "max_cells");
}

// Real ALS clouds carry noise returns (class 7 below the ground, class 18 in the sky: birds,
// clouds) and may flag points withheld (deleted): neither is a surface of the height map.
TEST(PointCloudProxy, NoiseClassesAndWithheldPointsAreLeftOut) {
  testing::ScratchDir dir;
  constexpr double x0 = 431000.0, y0 = 5123000.0;  // UTM: northings of 5e6 m
  std::vector<test::LasPoint> points;
  for (double y = 0; y <= 40; y += 0.5)
    for (double x = 0; x <= 40; x += 0.5) {
      const bool roof = x >= 10 && x < 30 && y >= 10 && y < 30;
      points.push_back({x0 + x, y0 + y, roof ? 12.0 : 0.0, roof ? 6 : 2});
    }
  points.push_back({x0 + 5, y0 + 5, 350.0, 18});   // high noise
  points.push_back({x0 + 6, y0 + 6, -40.0, 7});    // low noise
  test::LasPoint deleted{x0 + 35, y0 + 35, 200.0, 1};
  deleted.withheld = true;
  points.push_back(deleted);
  for (const int format : {1, 6}) {  // the flag sits in different bytes before and after LAS 1.4
    test::LasSpec spec;
    spec.minor = format == 6 ? 4 : 2;
    spec.format = format;
    spec.offset_x = x0;
    spec.offset_y = y0;
    ProxyOptions o;
    o.source = ProxySource::PointCloud;
    o.path = dir.write("noisy.las", test::make_las(spec, points));
    o.cell_size_m = 1.0;
    o.median_filter = false;  // so that a kept noise point would show in the heights
    const Proxy clean = build_proxy(o);
    EXPECT_NEAR(clean.height_map.height_range().second + clean.georeference.origin.z(), 12.0, 1e-3) << format;
    EXPECT_NEAR(clean.height_map.height_range().first + clean.georeference.origin.z(), 0.0, 1e-3) << format;
    EXPECT_EQ(clean.statistics["points_dropped_noise"], 2) << format;
    EXPECT_EQ(clean.statistics["points_withheld"], 1) << format;
    EXPECT_EQ(clean.statistics["points"], points.size() - 3) << format;
    o.drop_noise = false;  // kept on request: the sky point is then a column of the height map
    const Proxy noisy = build_proxy(o);
    EXPECT_NEAR(noisy.height_map.height_range().second + noisy.georeference.origin.z(), 350.0, 1e-3) << format;
    EXPECT_EQ(noisy.statistics["points_withheld"], 1) << format;  // deleted whatever drop_noise says
  }
}

TEST(NadirCapture, HidesOverhangsAndIsWatertight) {
  // Ground plane, a 4 m box and a floating slab (an overhang: free space below it at 0-4 m).
  TriangleMesh scene = testing::box_on_plane(4, 4, 4, 30);
  TriangleMesh slab = testing::box_on_plane(6, 2, 1, 0);
  slab.triangles.resize(12);
  slab.vertices.resize(8);
  for (Vec3f& v : slab.vertices) v += Vec3f(8, 0, 4);
  append_mesh(scene, slab);
  ProxyOptions o;
  o.gsd_m = 0.1;
  const Proxy p = build_proxy(o, &scene);
  EXPECT_TRUE(is_watertight(p.mesh));
  const HeightMap& h = p.height_map;
  EXPECT_FLOAT_EQ(h.at(h.column_of(0.0), h.row_of(0.0)), 4.0f);   // the box roof
  EXPECT_FLOAT_EQ(h.at(h.column_of(8.0), h.row_of(0.0)), 5.0f);   // under the slab: filled up
  EXPECT_FLOAT_EQ(h.at(h.column_of(-10.0), h.row_of(5.0)), 0.0f); // open ground
  EXPECT_THROW(build_proxy(ProxyOptions{}), ConfigError);          // no scene given
}

TEST(MeshProxy, UsesTheMeshAsIsWithAConservativeHeightField) {
  testing::ScratchDir dir;
  const TriangleMesh mesh = testing::box_on_plane(4, 6, 7, 20);
  write_mesh(dir.file("scene.obj"), mesh);
  const Proxy p = build_proxy(file_options(ProxySource::Mesh, dir.file("scene.obj")));
  EXPECT_EQ(p.mesh.num_triangles(), mesh.num_triangles());
  // Walls exactly on cell borders count for both cells: the field covers the box fully.
  EXPECT_FLOAT_EQ(p.height_map.at(p.height_map.column_of(1.99), p.height_map.row_of(2.99)), 7.0f);
  EXPECT_FLOAT_EQ(p.height_map.at(p.height_map.column_of(-8.0), p.height_map.row_of(-8.0)), 0.0f);

  ProxyOptions remesh = file_options(ProxySource::Mesh, dir.file("scene.obj"));
  remesh.remesh = true;
  EXPECT_TRUE(is_watertight(build_proxy(remesh).mesh));
}

TEST(ProxyConfig, SchemaBindsAndRejectsBadSections) {
  const ParameterSchema schema = proxy_schema();
  const ConfigNode ok = parse_yaml_string("source: dsm\npath: data/dsm.tif\ncell_size_m: 0.5\n", "test.yaml");
  const ProxyOptions o = proxy_options(bind_parameters(schema, ok, "proxy"), "/base");
  EXPECT_EQ(o.source, ProxySource::Dsm);
  EXPECT_EQ(o.path, std::filesystem::path("/base/data/dsm.tif"));
  EXPECT_DOUBLE_EQ(o.cell_size_m, 0.5);
  const ConfigNode no_path = parse_yaml_string("source: cityjson\n", "test.yaml");
  EXPECT_THROW(proxy_options(bind_parameters(schema, no_path, "proxy")), ConfigError);
  const ConfigNode typo = parse_yaml_string("sourc: dsm\n", "test.yaml");
  EXPECT_THROW(bind_parameters(schema, typo, "proxy"), ConfigError);
  const ConfigNode bad_source = parse_yaml_string("source: lidar\n", "test.yaml");
  EXPECT_THROW(bind_parameters(schema, bad_source, "proxy"), ConfigError);
}

TEST(Georeference, ParsesEpsgCodesInTheirCommonSpellings) {
  EXPECT_EQ(parse_epsg_code("EPSG:28992"), 28992);
  EXPECT_EQ(parse_epsg_code("urn:ogc:def:crs:EPSG::7415"), 7415);
  EXPECT_EQ(parse_epsg_code("https://www.opengis.net/def/crs/EPSG/0/7415"), 7415);
  EXPECT_EQ(parse_epsg_code("http://www.opengis.net/def/crs/EPSG/0/4979"), 4979);
  EXPECT_EQ(parse_epsg_code("local"), 0);
}

}  // namespace
}  // namespace reconplan::proxy
