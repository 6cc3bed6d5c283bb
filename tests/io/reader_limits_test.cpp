// The readers' limits on hostile input (issue 20): counts that overflow, elements that would spin,
// coordinates no place on Earth has, header counts that disagree with the data, directories given
// as files. Each must be one InputError naming the file, never a crash, hang or silent mesh.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <sstream>

#include "reconplan/io/mesh_io.h"
#include "reconplan/io/view_io.h"
#include "temp_dir.h"

namespace reconplan {
namespace {

using test::contains;
using test::input_error_of;

const std::string kTriangleOff = "0 0 0\n1 0 0\n0 1 0\n";

TEST(ReaderLimits, OffCountsThatOverflowAreRejected) {
  const test::TempDir dir;
  // num_vertices + num_faces overflowed a signed 64-bit sum (UBSan) before the check.
  const auto path = dir.write("huge.off", "OFF\n9223372036854775807 9223372036854775807 0\n" + kTriangleOff);
  const std::string message = input_error_of([&] { read_mesh(path); });
  EXPECT_TRUE(contains(message, "huge.off")) << message;
  EXPECT_TRUE(contains(message, "file ends early")) << message;
}

TEST(ReaderLimits, OffWithMoreDataThanTheHeaderSaysIsRejected) {
  const test::TempDir dir;
  // 3 vertices announced, 4 given: the 4th vertex line would otherwise be read as a face.
  const auto path = dir.write("extra.off", "OFF\n3 1 0\n" + kTriangleOff + "3 0 1 2\n3 0 2 1\n");
  const std::string message = input_error_of([&] { read_mesh(path); });
  EXPECT_TRUE(contains(message, "extra.off:7")) << message;
  EXPECT_TRUE(contains(message, "more data than the header announces")) << message;
}

TEST(ReaderLimits, CoordinatesBeyondEarthAreRejectedInEveryFormat) {
  const test::TempDir dir;
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 1e30\nf 1 2 3\n";
  const std::string off = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 1e30\n3 0 1 2\n";
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n0 0 0\n1 0 0\n0 1 1e30\n";
  EXPECT_TRUE(contains(input_error_of([&] { read_mesh(dir.write("a.obj", obj)); }), "a.obj:3: vertex has a coordinate beyond"));
  EXPECT_TRUE(contains(input_error_of([&] { read_mesh(dir.write("a.off", off)); }), "a.off:5: vertex has a coordinate beyond"));
  EXPECT_TRUE(contains(input_error_of([&] { read_point_cloud_ply(dir.write("a.ply", ply)); }), "vertex 2 has a coordinate beyond"));
  // UTM northings (5e6 m, 1e7 m false northing south) are fine.
  const auto utm = dir.write("utm.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\n"
                                        "property double z\nend_header\n500000 9999999 400\n");
  EXPECT_EQ(read_point_cloud_ply(utm).positions.size(), 1u);
}

TEST(ReaderLimits, BinaryPlyElementWithoutPropertiesAndAHugeCountDoesNotSpin) {
  const test::TempDir dir;
  std::string data = "ply\nformat binary_little_endian 1.0\nelement junk 9000000000000000000\nelement vertex 1\n"
                     "property float x\nproperty float y\nproperty float z\nend_header\n";
  const float xyz[3] = {1.0f, 2.0f, 3.0f};
  data.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  const PointCloud cloud = read_point_cloud_ply(dir.write("junk.ply", data));  // returns at once
  ASSERT_EQ(cloud.positions.size(), 1u);
  EXPECT_EQ(cloud.positions[0], Vec3f(1.0f, 2.0f, 3.0f));
}

TEST(ReaderLimits, DirectoriesGivenAsFilesAreInputErrors) {
  const test::TempDir dir;
  std::filesystem::create_directories(dir / "mesh.ply");
  std::filesystem::create_directories(dir / "views.csv");
  EXPECT_TRUE(contains(input_error_of([&] { read_mesh(dir / "mesh.ply"); }), "is a directory"));
  EXPECT_TRUE(contains(input_error_of([&] { read_views(dir / "views.csv"); }), "is a directory"));
}

TEST(ReaderLimits, ViewPositionsThatOverflowFloatAreRejected) {
  // Embree asserted (rc 134) on a view at 1e39 m, which is inf in single precision.
  std::istringstream csv("x,y,z,yaw_deg,pitch_deg\n1e39,0,10,0,-90\n");
  const std::string message = input_error_of([&] { read_views_csv(csv, "v.csv"); });
  EXPECT_TRUE(contains(message, "v.csv:2: x = 1e+39 is beyond")) << message;
  std::istringstream json(R"({"views": [{"x": 0, "y": 0, "z": -1e20, "yaw_deg": 0, "pitch_deg": -90}]})");
  EXPECT_TRUE(contains(input_error_of([&] { read_views_json(json, "v.json"); }), "z = -1e+20 is beyond"));
}

TEST(ReaderLimits, JsonNumberBeyondDoubleIsAnInputError) {
  // Found by fuzz_views: nlohmann throws out_of_range 406 (not parse_error) for 1e400, which
  // reached the CLI as an internal error.
  std::istringstream json(R"({"views": [{"x": 1e400, "y": 0, "z": 10, "yaw_deg": 0, "pitch_deg": -90}]})");
  const std::string message = input_error_of([&] { read_views_json(json, "v.json"); });
  EXPECT_TRUE(contains(message, "v.json: invalid JSON")) << message;
}

}  // namespace
}  // namespace reconplan
