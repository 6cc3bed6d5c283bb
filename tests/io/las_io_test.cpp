// LAS point clouds: files are built byte by byte here from the ASPRS specification (LAS 1.2
// R15 and 1.4 R15 tables), independently of the reader, at UTM coordinates where float reading
// would be off by decimetres.
#include "reconplan/io/las_io.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "reconplan/util/file_format.h"
#include "reconplan/io/point_cloud_io.h"
#include "las_writer.h"
#include "temp_dir.h"

namespace reconplan {
namespace {

using test::contains;
using test::input_error_of;
using test::LasPoint;
using test::LasSpec;
using test::make_las;

// UTM 31N coordinates with millimetres: as float, a northing of 5.1·10⁶ m has a step of 0.5 m.
const std::vector<LasPoint> kUtmPoints = {
    {431234.567, 5123456.789, 41.234, 2}, {431334.001, 5123556.003, 52.5, 6}, {431184.999, 5123399.111, 40.0, 2}};

void expect_exact(const PointCloud& cloud, const std::vector<LasPoint>& points) {
  ASSERT_EQ(cloud.positions.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3d read = cloud.positions[i].cast<double>() + cloud.origin;
    EXPECT_NEAR(read.x(), points[i].x, 1e-3) << i;
    EXPECT_NEAR(read.y(), points[i].y, 1e-3) << i;
    EXPECT_NEAR(read.z(), points[i].z, 1e-3) << i;
  }
}

TEST(LasIo, ReadsUtmCoordinatesToTheMillimetre) {
  const test::TempDir dir;
  const auto path = dir.write("utm.las", make_las({}, kUtmPoints));
  const PointCloud cloud = read_las(path);
  expect_exact(cloud, kUtmPoints);
  // The origin is the rounded centre, so local coordinates are small and the floats fine.
  EXPECT_NEAR(cloud.origin.y(), 5123478.0, 1.0);
  EXPECT_EQ(cloud.origin.z(), 0.0);
  EXPECT_LT(cloud.positions[0].cast<double>().head<2>().norm(), 200.0);
  ASSERT_EQ(cloud.classes.size(), 3u);
  EXPECT_EQ(cloud.classes[0], 2);
  EXPECT_EQ(cloud.classes[1], 6);
  EXPECT_TRUE(cloud.colors.empty());  // format 1 has no RGB
}

TEST(LasIo, ReadsLas14ColoursClassesAndTheWktCrs) {
  const test::TempDir dir;
  LasSpec spec;
  spec.minor = 4;
  spec.format = 7;
  spec.wkt = "PROJCRS[\"WGS 84 / UTM zone 31N\",ID[\"EPSG\",32631]]";
  std::vector<LasPoint> points = kUtmPoints;
  points[0].r = 65535, points[0].g = 32768, points[0].b = 0;
  points[1].classification = 200;  // formats 6..10 have a full byte
  const PointCloud cloud = read_las(dir.write("c.las", make_las(spec, points)));
  expect_exact(cloud, points);
  ASSERT_EQ(cloud.colors.size(), 3u);
  EXPECT_EQ(cloud.colors[0], (Eigen::Matrix<std::uint8_t, 3, 1>(255, 128, 0)));
  EXPECT_EQ(cloud.classes[1], 200);
  EXPECT_EQ(cloud.crs, spec.wkt);
}

TEST(LasIo, WithheldPointsAreCountedNotRead) {
  const test::TempDir dir;
  for (const int format : {1, 7}) {
    LasSpec spec;
    spec.minor = format == 7 ? 4 : 2;
    spec.format = format;
    std::vector<LasPoint> points = kUtmPoints;
    points[1].withheld = true;
    const PointCloud cloud = read_las(dir.write("w.las", make_las(spec, points)));
    EXPECT_EQ(cloud.withheld, 1u) << format;
    expect_exact(cloud, {kUtmPoints[0], kUtmPoints[2]});
    EXPECT_EQ(cloud.classes, (std::vector<std::uint8_t>{2, 2})) << format;  // the flag is not part of the class
  }
}

TEST(LasIo, NamesTheCompoundCrsOfGeoTiffKeys) {
  const test::TempDir dir;
  LasSpec spec;
  // KeyDirectoryVersion 1, revision 1.0, 3 keys: model type projected, ProjectedCSType 32631,
  // VerticalCSType 5773 (EGM96 height).
  spec.geokeys = {1, 1, 0, 3, 1024, 0, 1, 1, 3072, 0, 1, 32631, 4096, 0, 1, 5773};
  const PointCloud cloud = read_las(dir.write("k.las", make_las(spec, kUtmPoints)));
  EXPECT_EQ(cloud.crs, "EPSG:32631+5773");
}

TEST(LasIo, LocalDataStayUnshifted) {
  const test::TempDir dir;
  LasSpec spec;
  spec.offset_x = spec.offset_y = 0;
  const std::vector<LasPoint> points = {{1.5, -2.25, 3.0, 1}, {10, 20, 5, 1}};
  const PointCloud cloud = read_las(dir.write("local.las", make_las(spec, points)));
  EXPECT_EQ(cloud.origin, Vec3d::Zero());
  expect_exact(cloud, points);
}

TEST(LasIo, RefusesLazTruncatedAndBadScalesWithTheCause) {
  const test::TempDir dir;
  std::string laz = make_las({}, kUtmPoints);
  laz[104] = static_cast<char>(laz[104] | 0x80);  // LAZ marks compressed point formats with bit 7
  EXPECT_TRUE(contains(input_error_of([&] { read_las(dir.write("a.las", laz)); }), "pdal translate"));
  EXPECT_EQ(detect_file_format(dir / "a.las"), FileFormat::Laz);

  LasSpec truncated;
  truncated.announced_extra = 1000;
  const std::string message = input_error_of([&] { read_las(dir.write("t.las", make_las(truncated, kUtmPoints))); });
  EXPECT_TRUE(contains(message, "truncated")) << message;
  EXPECT_TRUE(contains(message, "1003 points")) << message;

  LasSpec zero_scale;
  zero_scale.scale = 1.0;
  std::string bad = make_las(zero_scale, kUtmPoints);
  const double zero = 0.0;
  std::memcpy(bad.data() + 139, &zero, sizeof zero);  // y scale
  EXPECT_TRUE(contains(input_error_of([&] { read_las(dir.write("s.las", bad)); }), "scale"));

  std::string huge_scale = make_las({}, kUtmPoints);
  const double kilometre = 1000.0;  // a unit mistake in the x scale: points 7·10¹⁰ m away
  std::memcpy(huge_scale.data() + 131, &kilometre, sizeof kilometre);
  const std::string far = input_error_of([&] { read_las(dir.write("far.las", huge_scale)); });
  EXPECT_TRUE(contains(far, "beyond +-1e8 m")) << far;

  std::string version = make_las({}, kUtmPoints);
  version[25] = 9;
  EXPECT_TRUE(contains(input_error_of([&] { read_las(dir.write("v.las", version)); }), "version 1.9"));
  EXPECT_TRUE(contains(input_error_of([&] { read_las(dir.write("short.las", std::string("LASF", 4))); }), "truncated"));
}

TEST(PointCloudIo, ChoosesTheReaderByContentNotByName) {
  const test::TempDir dir;
  const auto las = dir.write("cloud.txt", make_las({}, kUtmPoints));
  EXPECT_EQ(detect_file_format(las), FileFormat::Las);
  expect_exact(read_point_cloud(las), kUtmPoints);

  const auto ply = dir.write("cloud.dat",
                             "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
                             "property double z\nend_header\n431234.567 5123456.789 41.234\n431334.001 5123556.003 52.5\n");
  EXPECT_EQ(detect_file_format(ply), FileFormat::Ply);
  expect_exact(read_point_cloud(ply), {kUtmPoints[0], kUtmPoints[1]});

  const auto tiff = dir.write("dsm.las", std::string("II*\0\x08\0\0\0", 8));
  EXPECT_EQ(detect_file_format(tiff), FileFormat::Tiff);
  EXPECT_TRUE(contains(input_error_of([&] { read_point_cloud(tiff); }), "not a point cloud"));
  EXPECT_TRUE(contains(input_error_of([&] { detect_file_format(dir / ""); }), "directory"));
}

}  // namespace
}  // namespace reconplan
