// proxy.crs and proxy.crs_offset: the reference system of inputs that carry none (meshes, point
// clouds) or a wrong one, as the mission writers need it for latitude/longitude.
#include <gtest/gtest.h>

#include "reconplan/config/config_node.h"
#include "reconplan/io/mesh_io.h"
#include "reconplan/proxy/proxy_builder.h"
#include "test_helpers.h"

namespace reconplan::proxy {
namespace {

ProxyOptions options_from(const std::string& yaml) {
  return proxy_options(bind_parameters(proxy_schema(), parse_yaml_string(yaml, "proxy.yaml"), "proxy"));
}

TriangleMesh square(float size, float z) {
  TriangleMesh m;
  m.vertices = {{0, 0, z}, {size, 0, z}, {size, size, z}, {0, size, z}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(ProxyCrs, MeshGetsTheCrsAndTheOffsetOfItsFile) {
  testing::ScratchDir dir;
  write_mesh(dir.file("model.ply"), square(20, 3));
  const Proxy p = build_proxy(options_from("source: mesh\npath: " + dir.file("model.ply").string() +
                                           "\ncrs: EPSG:32631+5773\ncrs_offset: [842000, 5215000, 400]\n"));
  EXPECT_TRUE(p.georeference.known());
  EXPECT_EQ(p.georeference.definition(), "EPSG:32631+5773");
  EXPECT_EQ(p.georeference.origin, Vec3d(842000, 5215000, 400));
  EXPECT_EQ(p.georeference.to_crs(Vec3d(20, 20, 3)), Vec3d(842020, 5215020, 403));
}

TEST(ProxyCrs, CloudInCrsCoordinatesIsShiftedOnTopOfItsOffset) {
  testing::ScratchDir dir;
  PointCloud cloud;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) cloud.positions.emplace_back(842000.f + i, 5215000.f + j, i > 10 && i < 20 ? 8.f : 0.f);
  write_point_cloud_ply(dir.file("cloud.ply"), cloud);
  const Proxy p = build_proxy(options_from("source: point_cloud\npath: " + dir.file("cloud.ply").string() +
                                           "\ncrs: EPSG:32631\n"));
  EXPECT_EQ(p.georeference.epsg, 32631);
  EXPECT_NEAR(p.georeference.origin.x(), 842014.5, 0.6);  // the cloud's centre, whole metres
  EXPECT_NEAR(p.georeference.origin.y(), 5215014.5, 0.6);
  // The proxy lies where the cloud was in the file (its grid extends by up to one cell).
  const Box3f box = bounding_box(p.mesh);
  EXPECT_NEAR(box.min().x() + p.georeference.origin.x(), 842000.0, p.height_map.cell_size);
}

TEST(ProxyCrs, WithoutCrsAMeshStaysUnreferenced) {
  testing::ScratchDir dir;
  write_mesh(dir.file("model.ply"), square(20, 3));
  const Proxy p = build_proxy(options_from("source: mesh\npath: " + dir.file("model.ply").string() + "\n"));
  EXPECT_FALSE(p.georeference.known());
}

TEST(ProxyCrs, OffsetOnlyForMeshesAndClouds) {
  try {
    options_from("source: dsm\npath: a.tif\ncrs_offset: [1, 2, 3]\n");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("proxy.yaml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mesh and point_cloud"), std::string::npos) << e.what();
  }
  EXPECT_THROW(options_from("source: mesh\npath: a.ply\ncrs_offset: [1, 2]\n"), ConfigError);
}

}  // namespace
}  // namespace reconplan::proxy
