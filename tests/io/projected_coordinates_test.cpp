// Inputs in projected CRS coordinates (UTM northings of 5·10⁶ m) keep their millimetres: readers
// parse in double and shift to the local origin before rounding to float (local_frame.h).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "reconplan/geometry/local_frame.h"
#include "reconplan/io/mesh_io.h"
#include "temp_dir.h"

namespace reconplan {
namespace {

// A triangle of a UTM 32N building corner: as float, 5 333 444.444 m has a step of 0.5 m.
const Vec3d kCorners[3] = {{512345.678, 5333444.444, 312.345}, {512395.012, 5333444.444, 312.345},
                           {512345.678, 5333494.321, 340.001}};

void expect_exact(const std::vector<Vec3f>& local, const Vec3d& origin) {
  ASSERT_EQ(local.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const Vec3d read = local[static_cast<std::size_t>(i)].cast<double>() + origin;
    EXPECT_LT((read - kCorners[i]).cwiseAbs().maxCoeff(), 1e-3) << "vertex " << i << " read as " << read.transpose();
  }
}

std::string corner(int i, char separator = ' ') {
  std::ostringstream out;
  out.precision(12);
  out << kCorners[i].x() << separator << kCorners[i].y() << separator << kCorners[i].z();
  return out.str();
}

TEST(ProjectedCoordinates, MeshesOfEveryFormatKeepMillimetres) {
  const test::TempDir dir;
  const auto obj = dir.write("b.obj", "v " + corner(0) + "\nv " + corner(1) + "\nv " + corner(2) + "\nf 1 2 3\n");
  const auto off = dir.write("b.off", "OFF\n3 1 0\n" + corner(0) + "\n" + corner(1) + "\n" + corner(2) + "\n3 0 1 2\n");
  const auto ply = dir.write("b.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                                      "property double z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                      "end_header\n" + corner(0) + "\n" + corner(1) + "\n" + corner(2) + "\n3 0 1 2\n");
  for (const auto& path : {obj, off, ply}) {
    SCOPED_TRACE(path.string());
    Vec3d origin;
    const TriangleMesh mesh = read_mesh(path, origin);
    EXPECT_EQ(origin, Vec3d(512370.0, 5333469.0, 0.0));  // the rounded centre, heights absolute
    expect_exact(mesh.vertices, origin);
  }
}

TEST(ProjectedCoordinates, DoublePlyCloudsRoundTripThroughTheWriter) {
  const test::TempDir dir;
  const auto path = dir / "c.ply";  // binary little-endian doubles, as photogrammetry tools write them
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
           "property double z\nend_header\n";
    for (const Vec3d& c : kCorners) out.write(reinterpret_cast<const char*>(c.data()), 3 * sizeof(double));
  }
  const PointCloud cloud = read_point_cloud_ply(path);
  expect_exact(cloud.positions, cloud.origin);

  write_point_cloud_ply(dir / "again.ply", cloud, PlyEncoding::Ascii);
  std::ifstream again(dir / "again.ply");
  const std::string text((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("property double x"), std::string::npos) << "shifted clouds are written in file coordinates";
  const PointCloud reread = read_point_cloud_ply(dir / "again.ply");
  EXPECT_EQ(reread.origin, cloud.origin);
  expect_exact(reread.positions, reread.origin);
}

TEST(ProjectedCoordinates, LocalDataAreNotShifted) {
  const std::vector<Vec3d> local = {{-250, 10, 3}, {400, 99999, 40}};
  EXPECT_EQ(automatic_origin_for(local), Vec3d::Zero());
  const std::vector<Vec3d> far = {{-250, 10, 3}, {400, 100001, 40}};
  EXPECT_EQ(automatic_origin_for(far), Vec3d(75, 50006, 0));
}

}  // namespace
}  // namespace reconplan
