#include "reconplan/io/view_io.h"

#include <gtest/gtest.h>

#include <sstream>

#include "temp_dir.h"

namespace reconplan {
namespace {

using test::contains;
using test::input_error_of;

std::vector<ViewPose> sample_views() {
  std::vector<ViewPose> views;
  for (int i = 0; i < 7; ++i) {
    ViewPose v;
    v.position = Vec3d(0.1 * i - 3.0, 1e4 + i / 3.0, 25.0 + i);
    v.yaw_deg = 51.4 * i;
    v.pitch_deg = -90.0 + 13.0 * i;
    views.push_back(v);
  }
  return views;
}

void expect_same_views(const std::vector<ViewPose>& a, const std::vector<ViewPose>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position) << i;  // exact: full round-trip precision
    EXPECT_EQ(a[i].yaw_deg, b[i].yaw_deg) << i;
    EXPECT_EQ(a[i].pitch_deg, b[i].pitch_deg) << i;
  }
}

TEST(ViewIo, RoundTripCsvAndJson) {
  const test::TempDir dir;
  const auto views = sample_views();
  for (const std::string name : {"views.csv", "views.json"}) {
    write_views(dir / name, views);
    SCOPED_TRACE(name);
    expect_same_views(read_views(dir / name), views);
  }
  write_views(dir / "none.json", {});
  EXPECT_TRUE(read_views(dir / "none.json").empty());
  write_views(dir / "none.csv", {});
  EXPECT_TRUE(read_views(dir / "none.csv").empty());
}

TEST(ViewIo, CsvColumnsInAnyOrderWithExtraColumnsAndComments) {
  std::istringstream in(
      "# exported by a flight tool\n\n"
      "id, pitch_deg ,yaw_deg,z,y,x,gsd_m\n"
      "a,-45,90,30,-2.5,10,0.01\n"
      "  # a comment between rows\n"
      "b,+0,359.5,12,1e2,-1,x\r\n");
  const auto views = read_views_csv(in, "mem.csv");
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[0].position, Vec3d(10, -2.5, 30));
  EXPECT_EQ(views[0].yaw_deg, 90.0);
  EXPECT_EQ(views[0].pitch_deg, -45.0);
  EXPECT_EQ(views[1].position, Vec3d(-1, 100, 12));
  EXPECT_EQ(views[1].pitch_deg, 0.0);
}

TEST(ViewIo, CsvErrorsNameFileAndLine) {
  const auto error = [](const std::string& text) {
    return input_error_of([&] {
      std::istringstream in(text);
      read_views_csv(in, "v.csv");
    });
  };
  std::string m = error("# c\nx,y,z,yaw_deg\n1,2,3,4\n");
  EXPECT_TRUE(contains(m, "v.csv:2:") && contains(m, "lacks the column 'pitch_deg'")) << m;
  m = error("x,y,z,yaw_deg,pitch_deg\n1,2,3,4,-10\n1,2,abc,4,-10\n");
  EXPECT_TRUE(contains(m, "v.csv:3:") && contains(m, "column 'z' is not a number ('abc')")) << m;
  m = error("x,y,z,yaw_deg,pitch_deg\n1,2,3,4\n");
  EXPECT_TRUE(contains(m, "v.csv:2:") && contains(m, "expected 5 columns")) << m;
  m = error("x,y,z,yaw_deg,pitch_deg\n1,2,3,4,-95\n");
  EXPECT_TRUE(contains(m, "v.csv:2:") && contains(m, "outside [-90, 90]")) << m;
  m = error("x,y,z,yaw_deg,pitch_deg\n1,inf,3,4,-5\n");
  EXPECT_TRUE(contains(m, "v.csv:2:") && contains(m, "y is not finite")) << m;
  m = error("x,y,z,yaw_deg,pitch_deg\n1,,3,4,-5\n");
  EXPECT_TRUE(contains(m, "v.csv:2:") && contains(m, "column 'y' is not a number")) << m;
  m = error("# only comments\n");
  EXPECT_TRUE(contains(m, "no header")) << m;
}

TEST(ViewIo, JsonErrorsNameFileLineAndView) {
  const auto error = [](const std::string& text) {
    return input_error_of([&] {
      std::istringstream in(text);
      read_views_json(in, "v.json");
    });
  };
  std::string m = error("{\"views\": [\n  {\"x\": 1, \"y\": 2,\n   \"z\": }\n]}");
  EXPECT_TRUE(contains(m, "v.json:3:") && contains(m, "invalid JSON")) << m;
  m = error("{\"views\": [\n  {\"x\": 1, \"y\": 2, \"z\": 3, \"yaw_deg\": 0, \"pitch_deg\": -90},\n"
            "  {\"x\": 1, \"y\": 2, \"z\": 3, \"pitch_deg\": -90}\n]}");
  EXPECT_TRUE(contains(m, "v.json:3:") && contains(m, "views[1]: missing 'yaw_deg'")) << m;
  m = error("{\"name\": \"a [ list\", \"views\": [{\"x\": 1, \"y\": \"2\", \"z\": 3, \"yaw_deg\": 0, "
            "\"pitch_deg\": -90}]}");
  EXPECT_TRUE(contains(m, "v.json:1:") && contains(m, "views[0]: 'y' must be a number")) << m;
  m = error("{\"views\": [1]}");
  EXPECT_TRUE(contains(m, "views[0]: expected an object")) << m;
  m = error("[]");
  EXPECT_TRUE(contains(m, "expected an object with an array \"views\"")) << m;
  m = error("{\"views\": [{\"x\": 0, \"y\": 0, \"z\": 0, \"yaw_deg\": 0, \"pitch_deg\": 91}]}");
  EXPECT_TRUE(contains(m, "outside [-90, 90]")) << m;
}

TEST(ViewIo, FileLevelErrors) {
  const test::TempDir dir;
  EXPECT_TRUE(contains(input_error_of([&] { read_views(dir / "v.txt"); }), "unknown view file format"));
  EXPECT_TRUE(contains(input_error_of([&] { read_views(dir / "missing.csv"); }), "cannot open"));
  EXPECT_THROW(write_views(dir / "v.txt", sample_views()), Error);
  EXPECT_THROW(write_views(dir / "no" / "v.csv", sample_views()), Error);
}

}  // namespace
}  // namespace reconplan
