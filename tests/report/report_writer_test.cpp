// The report writer's parts: base64, display thinning, the map frame (against the published
// position of the RD New origin), and report.html of a small synthetic output directory, read back.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reconplan/io/mesh_io.h"
#include "reconplan/io/view_io.h"
#include "reconplan/report/base64.h"
#include "reconplan/report/display_decimation.h"
#include "reconplan/report/geo_frame.h"
#include "reconplan/report/map_layer.h"
#include "reconplan/report/plan_report.h"
#include "reconplan/util/error.h"

namespace reconplan::report {
namespace {

std::string encode(const std::string& text) {
  return base64_encode(std::as_bytes(std::span<const char>(text.data(), text.size())));
}

TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(encode(""), "");
  EXPECT_EQ(encode("f"), "Zg==");
  EXPECT_EQ(encode("fo"), "Zm8=");
  EXPECT_EQ(encode("foo"), "Zm9v");
  EXPECT_EQ(encode("foob"), "Zm9vYg==");
  EXPECT_EQ(encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(encode(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(DisplayDecimation, StrideKeepsBudgetAndOrder) {
  const auto all = strided_indices(5, 10);
  EXPECT_EQ(all, (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
  const auto some = strided_indices(1000, 7);
  ASSERT_EQ(some.size(), 7u);
  EXPECT_EQ(some.front(), 0u);
  for (std::size_t k = 1; k < some.size(); ++k) EXPECT_GT(some[k], some[k - 1]);
  EXPECT_LT(some.back(), 1000u);
  EXPECT_GT(some.back(), 800u);  // spread over the whole range
}

TriangleMesh grid_mesh(int n, double size) {
  TriangleMesh mesh;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = size * i / n, y = size * j / n;
      mesh.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(std::sin(x / 7.0)));
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
  }
  return mesh;
}

TEST(DisplayDecimation, LargeMeshIsSimplifiedToTheBudgetKeepingItsExtent) {
  const TriangleMesh mesh = grid_mesh(100, 100.0);  // 20,000 triangles
  EXPECT_EQ(decimate_for_display(mesh, 50'000).num_triangles(), mesh.num_triangles());
  const TriangleMesh shown = decimate_for_display(mesh, 2'000);
  EXPECT_LE(shown.num_triangles(), 2'000u);
  EXPECT_GT(shown.num_triangles(), 300u);
  const Box3f a = bounding_box(mesh), b = bounding_box(shown);
  EXPECT_LT((a.min() - b.min()).norm(), 10.0f);
  EXPECT_LT((a.max() - b.max()).norm(), 15.0f);
}

nlohmann::json summary_with_crs(int epsg, double x0, double y0) {
  nlohmann::json s;
  s["results"]["proxy"]["georeference"] = {{"epsg", epsg}, {"wkt", ""}, {"crs_name", ""}, {"origin", {x0, y0, 0.0}}, {"known", true}};
  return s;
}

TEST(GeoFrame, RdNewOriginIsAmersfoort) {
  // RD New (EPSG:28992) false origin 155000, 463000 is the Onze Lieve Vrouwetoren in Amersfoort:
  // 52.15517440 N, 5.38720621 E in ETRS89 (RDNAPTRANS); PROJ's Helmert shift is good to ~1 m,
  // while the Bessel datum alone would be ~100 m off.
  const auto frame = geo_frame_of_summary(summary_with_crs(28992, 155000.0, 463000.0));
  ASSERT_TRUE(frame);
  const Vec2d ll = frame->lon_lat(Vec3d::Zero());
  EXPECT_NEAR(ll.x(), 5.38720621, 3e-5);
  EXPECT_NEAR(ll.y(), 52.15517440, 3e-5);
  const Vec2d back = frame->local_xy(ll, 0.0);
  EXPECT_NEAR(back.x(), 0.0, 1e-3);
  EXPECT_NEAR(back.y(), 0.0, 1e-3);
  // Compound RD New + NAP (what the CityJSON test data declare) maps the same horizontally.
  const auto compound = geo_frame_of_summary(summary_with_crs(7415, 155000.0, 463000.0));
  ASSERT_TRUE(compound);
  EXPECT_NEAR(compound->lon_lat(Vec3d::Zero()).x(), ll.x(), 1e-9);
  // A CRS given only by name (proxy.crs) is understood too.
  nlohmann::json by_name = summary_with_crs(0, 155000.0, 463000.0);
  by_name["results"]["proxy"]["georeference"]["crs_name"] = "EPSG:28992";
  const auto named = geo_frame_of_summary(by_name);
  ASSERT_TRUE(named);
  EXPECT_NEAR(named->lon_lat(Vec3d::Zero()).y(), ll.y(), 1e-9);
}

TEST(GeoFrame, InputCrsWinsOverMissionOriginAndNoneWithoutEither) {
  nlohmann::json s = summary_with_crs(28992, 155000.0, 463000.0);
  s["config"]["mission"]["geodetic_origin"] = {{"lat", 47.3769}, {"lon", 8.5417}, {"h", 408.0}};
  EXPECT_NEAR(geo_frame_of_summary(s)->lon_lat(Vec3d::Zero()).y(), 52.15517440, 3e-5);  // as the missions
  s["results"]["proxy"]["georeference"]["known"] = false;
  const auto frame = geo_frame_of_summary(s);
  ASSERT_TRUE(frame);
  const Vec2d origin = frame->lon_lat(Vec3d::Zero());
  EXPECT_NEAR(origin.x(), 8.5417, 1e-9);
  EXPECT_NEAR(origin.y(), 47.3769, 1e-9);
  // 1 km east: the longitude grows by 1000 / (N cos φ) radians (N: WGS84 prime vertical radius).
  const double phi = 47.3769 * M_PI / 180, e2 = 6.69437999014e-3;
  const double n = 6378137.0 / std::sqrt(1 - e2 * std::sin(phi) * std::sin(phi));
  const Vec2d east = frame->lon_lat(Vec3d(1000, 0, 0));
  EXPECT_NEAR(east.x() - origin.x(), 1000.0 / (n * std::cos(phi)) * 180 / M_PI, 1e-6);
  EXPECT_NEAR(east.y(), origin.y(), 1e-4);
  EXPECT_FALSE(geo_frame_of_summary(nlohmann::json::object()));
}

TEST(MapLayer, GridLinesLieOnTheirLatitudeOrLongitude) {
  const auto frame = geo_frame_of_summary(summary_with_crs(28992, 155000.0, 463000.0));
  const nlohmann::json map = map_layer_json(*frame, Vec2d(-500, -400), Vec2d(600, 700), 0.0, {});
  ASSERT_GE(map["graticule"].size(), 4u);
  for (const auto& line : map["graticule"]) {
    const bool parallel = line["axis"] == "lat";
    const auto& xy = line["xy"];
    for (std::size_t k = 0; k < xy.size(); k += 2) {
      const Vec2d ll = frame->lon_lat({xy[k].get<double>(), xy[k + 1].get<double>(), 0.0});
      EXPECT_NEAR(parallel ? ll.y() : ll.x(), line["value"].get<double>(), 1e-8);
    }
  }
  EXPECT_LT(map["lon_lat_to_local"]["max_error_m"].get<double>(), 1.0);  // affine tile placement
  EXPECT_FALSE(map.contains("tile_url"));  // no tiles unless configured
}

TEST(MapLayer, AreaWithoutExtentInLonLatGetsNoGraticuleInsteadOfEndlessLines) {
  // A point-sized area: its lon/lat span is 0 and there is no grid step to draw (the loop that
  // stepped by it never ended until the memory was gone; found by fuzz_report).
  nlohmann::json s = nlohmann::json::object();
  s["config"]["mission"]["geodetic_origin"] = {{"lat", 47.3769}, {"lon", 8.5417}, {"h", 408.0}};
  const auto frame = geo_frame_of_summary(s);
  ASSERT_TRUE(frame);
  const nlohmann::json point = map_layer_json(*frame, Vec2d(5, 5), Vec2d(5, 5), 0.0, {});
  EXPECT_TRUE(point["graticule"].empty());
  EXPECT_NEAR(point["lon_lat_bounds"][1].get<double>(), 47.3769, 1e-3);
  // A millimetre-sized one: a step far below the spacing of doubles at 8.5° still gives a bounded
  // number of lines.
  const nlohmann::json tiny = map_layer_json(*frame, Vec2d(0, 0), Vec2d(1e-3, 1e-3), 0.0, {});
  EXPECT_LE(tiny["graticule"].size(), 32u);
}

TEST(MapLayer, SummaryWithAnOriginBeyondSpaceIsAnInputErrorNamingIt) {
  // fuzz_report's finding (tests/fuzz/README.md): a summary.json whose mission.geodetic_origin.h
  // is 4.2e62 m made the report allocate until it was killed.
  const auto dir = std::filesystem::temp_directory_path() / "reconplan_report_origin_height";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  nlohmann::json summary = {{"status", "complete"}, {"results", {{"engine", {{"max_distance_m", 40.0}}}}}};
  summary["config"]["mission"]["geodetic_origin"] = {{"lat", 23.37}, {"lon", 4.58}, {"h", 4.1777e62}};
  std::ofstream(dir / "summary.json") << summary.dump();
  const std::vector<ViewPose> views = {ViewPose{Vec3d(0, 0, 30), 0, -90}, ViewPose{Vec3d(20, 0, 30), 0, -90}};
  write_views(dir / "views.json", views);
  try {
    write_plan_report(dir);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("summary.json"), std::string::npos) << what;
    EXPECT_NE(what.find("geodetic_origin.h"), std::string::npos) << what;
  }
  std::filesystem::remove_all(dir);
}

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(PlanReport, SyntheticPlanRoundTripsThroughThePage) {
  const auto dir = std::filesystem::temp_directory_path() / "reconplan_report_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  nlohmann::json summary = {{"version", "test"}, {"stages", {{"proxy", 0.5}}}, {"total_seconds", 1.0},
                            {"results", {{"engine", {{"max_distance_m", 40.0}}}}}};
  std::ofstream(dir / "summary.json") << summary.dump();
  std::vector<ViewPose> views(3);
  for (int i = 0; i < 3; ++i) views[i] = ViewPose{Vec3d(10.0 * i, 5.0, 30.0), 90.0 * i, -60.0};
  write_views(dir / "views.json", views);
  write_mesh(dir / "proxy.ply", grid_mesh(4, 40.0));
  PointCloud cloud;
  for (int i = 0; i < 10; ++i) {
    cloud.positions.emplace_back(4.0f * i, 3.0f, 0.0f);
    cloud.normals.emplace_back(0.0f, 0.0f, 1.0f);
    cloud.values.push_back(0.3f * i);
  }
  cloud.value_name = "reconstructability";
  write_point_cloud_ply(dir / "samples.ply", cloud);

  const auto path = write_plan_report(dir);
  const std::string page = file_text(path);
  EXPECT_EQ(page.find("{{"), std::string::npos) << "a template marker was left";
  const std::string open = "<script type=\"application/json\" id=\"report-meta\">";
  const std::size_t start = page.find(open) + open.size();
  const nlohmann::json meta = nlohmann::json::parse(page.substr(start, page.find("</script>", start) - start));
  EXPECT_EQ(meta["views"]["count"], 3);
  EXPECT_EQ(meta["samples"]["count"], 10);
  EXPECT_EQ(meta["mesh"]["file"], "proxy.ply");
  EXPECT_FALSE(meta.contains("map"));  // not georeferenced
  EXPECT_EQ(meta["summary"]["total_seconds"], 1.0);

  // view_poses: float32 x, y, z relative to the display origin, yaw, pitch.
  const std::string marker = "data-buffer=\"view_poses\" data-type=\"f32\">";
  const std::size_t at = page.find(marker);
  ASSERT_NE(at, std::string::npos);
  const std::string b64 = page.substr(at + marker.size(), page.find("</script>", at) - at - marker.size());
  std::string bytes;
  for (std::size_t k = 0; k + 4 <= b64.size(); k += 4) {  // decode (test-local, independent of the encoder)
    auto value = [](char c) -> int {
      if (c >= 'A' && c <= 'Z') return c - 'A';
      if (c >= 'a' && c <= 'z') return c - 'a' + 26;
      if (c >= '0' && c <= '9') return c - '0' + 52;
      return c == '+' ? 62 : c == '/' ? 63 : -1;
    };
    const int v[4] = {value(b64[k]), value(b64[k + 1]), value(b64[k + 2]), value(b64[k + 3])};
    bytes += static_cast<char>(v[0] << 2 | v[1] >> 4);
    if (v[2] >= 0) bytes += static_cast<char>((v[1] & 15) << 4 | v[2] >> 2);
    if (v[3] >= 0) bytes += static_cast<char>((v[2] & 3) << 6 | v[3]);
  }
  ASSERT_EQ(bytes.size(), 3u * 5u * sizeof(float));
  std::vector<float> poses(15);
  std::memcpy(poses.data(), bytes.data(), bytes.size());
  const auto& origin = meta["origin"];
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(poses[5 * i] + origin[0].get<double>(), views[i].position.x(), 1e-4);
    EXPECT_NEAR(poses[5 * i + 2] + origin[2].get<double>(), views[i].position.z(), 1e-4);
    EXPECT_NEAR(poses[5 * i + 3], views[i].yaw_deg, 1e-4);
    EXPECT_NEAR(poses[5 * i + 4], views[i].pitch_deg, 1e-4);
  }
  std::filesystem::remove_all(dir);
}

TEST(PlanReport, DirectoryWithoutPlanIsAClearError) {
  const auto dir = std::filesystem::temp_directory_path() / "reconplan_report_empty";
  std::filesystem::create_directories(dir);
  try {
    write_plan_report(dir);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no summary.json"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace reconplan::report
