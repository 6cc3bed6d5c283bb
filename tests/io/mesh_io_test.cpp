#include "reconplan/io/mesh_io.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <filesystem>

#include "../geometry/test_meshes.h"
#include "temp_dir.h"

namespace reconplan {
namespace {

using test::contains;
using test::input_error_of;
using Color = Eigen::Matrix<std::uint8_t, 3, 1>;

TriangleMesh colored_cube() {
  TriangleMesh cube = test::make_box(Vec3f(-1.25f, 0.1f, 3.0f), Vec3f(2.5f, 7.3f, 40.125f));
  for (std::size_t i = 0; i < cube.num_vertices(); ++i) {
    cube.vertex_colors.emplace_back(static_cast<std::uint8_t>(30 * i), 255, static_cast<std::uint8_t>(i));
  }
  return cube;
}

void expect_same_mesh(const TriangleMesh& a, const TriangleMesh& b) {
  EXPECT_EQ(a.vertices, b.vertices);  // exact: writers print shortest round-trip floats
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.vertex_colors, b.vertex_colors);
}

TEST(MeshIo, RoundTripEveryFormatWithAndWithoutColours) {
  const test::TempDir dir;
  for (const bool with_colors : {false, true}) {
    TriangleMesh mesh = colored_cube();
    if (!with_colors) mesh.vertex_colors.clear();
    for (const std::string name : {"m.obj", "m.off", "m.ply", "m.OBJ"}) {
      write_mesh(dir / name, mesh);
      SCOPED_TRACE(name);
      expect_same_mesh(read_mesh(dir / name), mesh);
    }
    write_mesh(dir / "ascii.ply", mesh, PlyEncoding::Ascii);
    expect_same_mesh(read_mesh(dir / "ascii.ply"), mesh);
  }
}

TEST(MeshIo, BinaryPlyIsCompactLittleEndian) {
  const test::TempDir dir;
  const TriangleMesh cube = test::make_unit_cube();
  write_mesh(dir / "cube.ply", cube, PlyEncoding::BinaryLittleEndian);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment written by reconplan (ENU metres)\n"
      "element vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_EQ(std::filesystem::file_size(dir / "cube.ply"), header.size() + 8 * 12 + 12 * 13);
  expect_same_mesh(read_mesh(dir / "cube.ply"), cube);
}

TEST(MeshIo, LargeBinaryRoundTrip) {
  const test::TempDir dir;
  const TriangleMesh soup = test::make_triangle_soup(20000, 100.0f, 2.0f, 8);
  write_mesh(dir / "soup.ply", soup);
  expect_same_mesh(read_mesh(dir / "soup.ply"), soup);
}

// Big-endian encoding written by hand: the reader must swap bytes.
template <class T>
void put_big_endian(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::little) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

TEST(MeshIo, ReadsHandWrittenBigEndianPlyWithIntListCountsAndExtraElements) {
  std::string ply =
      "ply\nformat binary_big_endian 1.0\ncomment hand made\n"
      "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float quality\n"
      "element face 1\nproperty list int int vertex_indices\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  const double xyz[4][3] = {{0, 0, 0}, {2, 0, 0}, {2, 3, 0}, {0, 3, 0.5}};
  for (int i = 0; i < 4; ++i) {
    for (double v : xyz[i]) put_big_endian(ply, v);
    for (std::uint8_t c : {std::uint8_t(10 * i), std::uint8_t(20), std::uint8_t(250)}) ply += static_cast<char>(c);
    put_big_endian(ply, 0.5f * i);
  }
  put_big_endian<std::int32_t>(ply, 4);  // one quad
  for (std::int32_t v : {0, 1, 2, 3}) put_big_endian(ply, v);
  put_big_endian<std::int32_t>(ply, 0);
  put_big_endian<std::int32_t>(ply, 1);
  const test::TempDir dir;
  const auto path = dir.write("be.ply", ply);

  const TriangleMesh mesh = read_mesh(path);
  ASSERT_EQ(mesh.num_vertices(), 4u);
  EXPECT_EQ(mesh.vertices[2], Vec3f(2, 3, 0));
  EXPECT_EQ(mesh.vertices[3], Vec3f(0, 3, 0.5f));
  ASSERT_EQ(mesh.num_triangles(), 2u);  // the quad, fan-triangulated
  EXPECT_EQ(mesh.triangles[0], Vec3i(0, 1, 2));
  EXPECT_EQ(mesh.triangles[1], Vec3i(0, 2, 3));
  ASSERT_EQ(mesh.vertex_colors.size(), 4u);
  EXPECT_EQ(mesh.vertex_colors[3], Color(30, 20, 250));

  const PointCloud cloud = read_point_cloud_ply(path);
  EXPECT_EQ(cloud.value_name, "quality");
  ASSERT_EQ(cloud.values.size(), 4u);
  EXPECT_EQ(cloud.values[3], 1.5f);
  EXPECT_TRUE(cloud.normals.empty());
}

TEST(MeshIo, ReadsAsciiPlyWithPolygonsCommentsAndFloatColours) {
  const test::TempDir dir;
  const auto path = dir.write("a.ply",
                              "ply\r\nformat ascii 1.0\r\ncomment CRLF line ends\r\n"
                              "element vertex 5\r\nproperty float x\r\nproperty float y\r\n"
                              "property float z\r\nproperty float red\r\nproperty float green\r\n"
                              "property float blue\r\nelement face 2\r\n"
                              "property list uchar uint vertex_indices\r\nend_header\r\n"
                              "0 0 0 1 0 0\r\n1 0 0 0 1 0\r\n1 1 0 0 0 1\r\n0 1 0 1 1 1\r\n"
                              "0.5 0.5 1 0.5 0.5 0.5\r\n"
                              "3 0 1 4\r\n5 1 2 3 0 4\r\n");
  const TriangleMesh mesh = read_mesh(path);
  EXPECT_EQ(mesh.num_triangles(), 4u);  // a triangle and a pentagon (3 triangles)
  EXPECT_EQ(mesh.triangles[3], Vec3i(1, 0, 4));
  EXPECT_EQ(mesh.vertex_colors[0], Color(255, 0, 0));
  EXPECT_EQ(mesh.vertex_colors[4], Color(128, 128, 128));
}

// fuzz_mesh found a float colour property holding NaN, next to uchar ones, converted to an integer
// (undefined behaviour, reported by the CI stage's UBSan): NaN channels are black in either layout.
TEST(MeshIo, NanColourChannelsAreBlack) {
  const test::TempDir dir;
  const std::string vertices = "0 0 0 255 nan 10.7\n1 0 0 7 8 nan\n0 1 0 1 2 3\n3 0 1 2\n";
  const auto mixed = dir.write("mixed.ply",
                               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                               "property float z\nproperty uchar red\nproperty float green\nproperty float blue\n"
                               "element face 1\nproperty list uchar int vertex_indices\nend_header\n" + vertices);
  const TriangleMesh m = read_mesh(mixed);
  ASSERT_EQ(m.vertex_colors.size(), 3u);
  EXPECT_EQ(m.vertex_colors[0], Color(255, 0, 10));
  EXPECT_EQ(m.vertex_colors[1], Color(7, 8, 0));
  EXPECT_EQ(m.vertex_colors[2], Color(1, 2, 3));

  const auto unit = dir.write("unit.obj", "v 0 0 0 nan 1 0.5\nv 1 0 0 0 0 0\nv 0 1 0 1 1 1\nf 1 2 3\n");
  const TriangleMesh u = read_mesh(unit);
  ASSERT_EQ(u.vertex_colors.size(), 3u);
  EXPECT_EQ(u.vertex_colors[0], Color(0, 255, 128));
}

// Found by fuzz_mesh: an ascii PLY may write 3.3e88 or inf where its header says int; the out-of-range
// face index was converted to an integer for the error message (undefined behaviour, UBSan). Integer
// values outside their PLY type are now an error naming the value and the type.
TEST(MeshIo, AsciiPlyIntegersOutsideTheirTypeAreRejected) {
  const test::TempDir dir;
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n";
  for (const std::string face : {"3 0 1 3.33e88", "3 0 1 inf", "3 0 1 -inf", "3 0 1 2147483648", "300 0 1 2"}) {
    const auto path = dir.write("big.ply", header + face + "\n");
    const std::string message = input_error_of([&] { read_mesh(path); });
    EXPECT_TRUE(contains(message, "outside the range of PLY type")) << face << ": " << message;
    EXPECT_TRUE(contains(message, "big.ply")) << message;
  }
}

TEST(MeshIo, ReadsObjFaceFormsNegativeIndicesAndPolygons) {
  const test::TempDir dir;
  const auto path = dir.write("a.obj",
                              "# a comment\nmtllib x.mtl\no thing\n"
                              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                              "vt 0 0\nvt 1 0\nvn 0 0 1\n"
                              "f 1/1/1 2/2/1 3/1/1\n"   // v/vt/vn
                              "f 1//1 3//1 4//1\n"      // v//vn
                              "v 0.5 0.5 1 # trailing comment\n"
                              "f -5/1 -4/2 -1\n"        // v/vt and negative (relative) indices
                              "usemtl red\ns off\n"
                              "f 1 2 3 4\n");           // quad
  const TriangleMesh mesh = read_mesh(path);
  ASSERT_EQ(mesh.num_vertices(), 5u);
  ASSERT_EQ(mesh.num_triangles(), 5u);
  EXPECT_EQ(mesh.triangles[0], Vec3i(0, 1, 2));
  EXPECT_EQ(mesh.triangles[1], Vec3i(0, 2, 3));
  EXPECT_EQ(mesh.triangles[2], Vec3i(0, 1, 4));
  EXPECT_EQ(mesh.triangles[3], Vec3i(0, 1, 2));
  EXPECT_EQ(mesh.triangles[4], Vec3i(0, 2, 3));
  EXPECT_TRUE(mesh.vertex_colors.empty());
}

TEST(MeshIo, ReadsOffWithCommentsCountsOnTheHeaderLineAndCoff) {
  const test::TempDir dir;
  const TriangleMesh off = read_mesh(dir.write("a.off",
                                               "OFF 4 1 0\n# comment\n0 0 0\n1 0 0\n\n1 1 0\n0 1 0\n"
                                               "4 0 1 2 3 255 0 0\n"));
  EXPECT_EQ(off.num_triangles(), 2u);
  const TriangleMesh coff = read_mesh(dir.write("b.off",
                                                "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
                                                "0 1 0 0.0 0.0 1.0 1.0\n3 0 1 2\n"));
  ASSERT_EQ(coff.vertex_colors.size(), 3u);
  EXPECT_EQ(coff.vertex_colors[1], Color(0, 255, 0));
  EXPECT_EQ(coff.vertex_colors[2], Color(0, 0, 255));
}

TEST(MeshIo, PointCloudRoundTripAsciiAndBinary) {
  const test::TempDir dir;
  PointCloud cloud;
  for (int i = 0; i < 50; ++i) {
    cloud.positions.emplace_back(0.1f * i, -3.7f * i, 1e3f + i);
    cloud.normals.push_back(Vec3f(i, 1, 2).normalized());
    cloud.colors.emplace_back(static_cast<std::uint8_t>(i), 7, 200);
    cloud.values.push_back(0.013f * i);
  }
  cloud.value_name = "reconstructability";
  for (const PlyEncoding encoding : {PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian}) {
    write_point_cloud_ply(dir / "c.ply", cloud, encoding);
    const PointCloud back = read_point_cloud_ply(dir / "c.ply");
    EXPECT_EQ(back.positions, cloud.positions);
    EXPECT_EQ(back.normals, cloud.normals);
    EXPECT_EQ(back.colors, cloud.colors);
    EXPECT_EQ(back.values, cloud.values);
    EXPECT_EQ(back.value_name, "reconstructability");
  }
  PointCloud bare;
  bare.positions = {Vec3f(1, 2, 3)};
  write_point_cloud_ply(dir / "bare.ply", bare);
  const PointCloud back = read_point_cloud_ply(dir / "bare.ply");
  EXPECT_EQ(back.positions, bare.positions);
  EXPECT_TRUE(back.normals.empty() && back.colors.empty() && back.values.empty());

  PointCloud inconsistent = cloud;
  inconsistent.values.pop_back();
  EXPECT_THROW(write_point_cloud_ply(dir / "bad.ply", inconsistent), Error);
}

// --- malformed input: one InputError naming the file, the line where there is one, and the problem

struct BadFile {
  std::string name, content;
  std::vector<std::string> expected;  // substrings of the message
};

TEST(MeshIo, MalformedTextFilesNameFileLineAndProblem) {
  const test::TempDir dir;
  const std::string ply_head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\nelement face 1\n"
                               "property list uchar int vertex_indices\nend_header\n";
  const std::vector<BadFile> cases = {
      {"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", {"index.obj:4:", "index 9", "3 vertices"}},
      {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", {"zero.obj:4:", "index 0"}},
      {"nan.obj", "v 0 0 0\nv nan 0 0\n", {"nan.obj:2:", "non-finite"}},
      {"inf.obj", "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n", {"inf.obj:2:", "non-finite"}},
      {"word.obj", "v 0 zero 0\n", {"word.obj:1:", "'zero' is not a number"}},
      {"short.obj", "v 0 0\n", {"short.obj:1:", "3 coordinates"}},
      {"two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", {"two.obj:3:", "at least 3"}},
      {"degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", {"degenerate.obj", "degenerate"}},
      {"empty.obj", "# nothing\n", {"empty.obj", "no faces"}},
      {"index.ply", ply_head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", {"index.ply:13:", "face 0", "index 5"}},
      {"nan.ply", ply_head + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", {"nan.ply:11:", "vertex 1", "non-finite"}},
      {"word.ply", ply_head + "0 0 0\n1 x 0\n", {"word.ply:11:", "'x' is not a number", "property 'y'"}},
      {"early.ply", ply_head + "0 0 0\n1 0 0\n", {"early.ply:12:", "end of file", "element 'vertex'"}},
      {"cut.ply", ply_head + "0 0 0\n1 0 0\n0 1 0\n3 0 1", {"cut.ply:13:", "end of file", "element 'face'"}},
      {"magic.ply", "plx\n", {"magic.ply:1:", "not a PLY file"}},
      {"format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", {"format.ply:2:", "unsupported PLY format"}},
      {"type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", {"type.ply:4:", "unknown PLY type"}},
      {"noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\n", {"noend.ply", "end_header"}},
      {"noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n", {"noxyz.ply", "x, y, z"}},
      {"count.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", {"count.off", "ends early"}},
      {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", {"index.off:6:", "index 3 out of range"}},
      {"magic.off", "OFX\n", {"magic.off:1:", "not an OFF file"}},
      {"mesh.stl", "solid\n", {"mesh.stl", "unknown mesh format '.stl'"}},
  };
  for (const BadFile& bad : cases) {
    const auto path = dir.write(bad.name, bad.content);
    const std::string message = input_error_of([&] { read_mesh(path); });
    for (const std::string& part : bad.expected) {
      EXPECT_TRUE(contains(message, part)) << bad.name << ": '" << part << "' not in: " << message;
    }
    EXPECT_TRUE(contains(message, (dir / bad.name).string())) << message;
  }
  EXPECT_TRUE(contains(input_error_of([&] { read_mesh(dir / "missing.obj"); }), "cannot open"));
}

TEST(MeshIo, TruncatedBinaryPlyIsAnError) {
  const test::TempDir dir;
  write_mesh(dir / "full.ply", test::make_unit_cube());
  std::string data;
  {
    std::ifstream in(dir / "full.ply", std::ios::binary);
    data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // Cut inside the last face: the counts fit, the data does not.
  const std::string cut = dir.write("cut.ply", data.substr(0, data.size() - 5)).string();
  const std::string message = input_error_of([&] { read_mesh(cut); });
  EXPECT_TRUE(contains(message, "truncated")) << message;
  EXPECT_TRUE(contains(message, "element 'face' entry 11")) << message;
  // Cut inside the vertices: the announced entries cannot fit at all.
  const std::string short_file = dir.write("short.ply", data.substr(0, data.size() - 200)).string();
  EXPECT_TRUE(contains(input_error_of([&] { read_mesh(short_file); }), "truncated"));
}

TEST(MeshIo, BinaryFaceIndexOutOfRangeNamesTheFace) {
  const test::TempDir dir;
  TriangleMesh cube = test::make_unit_cube();
  cube.triangles[5] = Vec3i(0, 1, 2);
  write_mesh(dir / "ok.ply", cube);
  std::string data;
  {
    std::ifstream in(dir / "ok.ply", std::ios::binary);
    data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // Patch the last index of face 5 (1 count byte + 3 ints per face) to 42.
  const std::size_t face5_last = data.size() - 12 * 13 + 5 * 13 + 1 + 8;
  const std::int32_t bad = 42;
  std::memcpy(&data[face5_last], &bad, 4);  // the test host is little endian like the file
  const auto path = dir.write("bad.ply", data);
  const std::string message = input_error_of([&] { read_mesh(path); });
  EXPECT_TRUE(contains(message, "face 5 has vertex index 42 out of range")) << message;
}

TEST(MeshIo, WriteErrors) {
  const test::TempDir dir;
  EXPECT_THROW(write_mesh(dir / "m.stl", test::make_unit_cube()), Error);
  EXPECT_THROW(write_mesh(dir / "no_such_dir" / "m.ply", test::make_unit_cube()), Error);
  TriangleMesh bad = test::make_unit_cube();
  bad.triangles[0][0] = 100;
  EXPECT_THROW(write_mesh(dir / "m.ply", bad), Error);
}

}  // namespace
}  // namespace reconplan
