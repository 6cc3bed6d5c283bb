// Initial networks: grid spacing from footprint and overlap, the oblique grid's composition
// (Fig. 11), uniform counts, and the move into the safe airspace.
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "reconplan/planning/initial_views.h"
#include "reconplan/planning/initial_views_config.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

NetworkArea area(double w, double h, double ground = 0.0) {
  NetworkArea a;
  a.bounds = Box3d(Vec3d(-w / 2, -h / 2, ground), Vec3d(w / 2, h / 2, ground + 20));
  return a;
}

TEST(NadirGrid, SpacingFollowsFootprintAndOverlap) {
  const Camera camera;
  NadirGridOptions o;
  o.altitude_m = 25;
  const InitialNetwork net = nadir_grid(area(100, 60, 2.0), camera, o);
  const double dx = camera.footprint_width_m(25) * 0.2, dy = camera.footprint_height_m(25) * 0.2;
  const auto nx = static_cast<std::size_t>(std::ceil(100 / dx)) + 1, ny = static_cast<std::size_t>(std::ceil(60 / dy)) + 1;
  ASSERT_EQ(net.views.size(), nx * ny);
  double min_x = 1e9, max_x = -1e9;
  for (const ViewPose& v : net.views) {
    EXPECT_DOUBLE_EQ(v.position.z(), 27.0);  // altitude above the ground at z = 2
    EXPECT_EQ(v.pitch_deg, -90.0);
    min_x = std::min(min_x, v.position.x()), max_x = std::max(max_x, v.position.x());
  }
  EXPECT_NEAR(max_x - min_x, dx * (nx - 1), 1e-9);
  EXPECT_NEAR(min_x + max_x, 0.0, 1e-9);  // centred on the scene
  // Consecutive views of one flight line are dy apart.
  EXPECT_NEAR((net.views[1].position - net.views[0].position).norm(), dy, 1e-9);
  // A target GSD sets the altitude.
  o.target_gsd_m = 0.01;
  EXPECT_NEAR(nadir_grid(area(100, 60), camera, o).views[0].position.z(), camera.distance_for_gsd(0.01), 1e-9);
  o.forward_overlap = 1.0;
  EXPECT_THROW(nadir_grid(area(100, 60), camera, o), ConfigError);
}

TEST(ObliqueGrid, TwentyPercentPerDirection) {
  const InitialNetwork net = oblique_grid(area(80, 80), 103, 30.0);
  ASSERT_EQ(net.views.size(), 103u);
  std::map<std::pair<int, int>, int> groups;
  for (const ViewPose& v : net.views) groups[{static_cast<int>(v.yaw_deg), static_cast<int>(v.pitch_deg)}]++;
  ASSERT_EQ(groups.size(), 5u);
  EXPECT_EQ((groups[{0, -90}]), 21);
  for (auto key : {std::pair{0, -45}, {90, -45}, {180, -45}, {270, -45}}) EXPECT_GE(groups[key], 20);
  // Views looking north stand south of the scene centre on average, and so on.
  double north_y = 0, east_x = 0;
  for (const ViewPose& v : net.views) {
    if (v.pitch_deg == -45 && v.yaw_deg == 0) north_y += v.position.y();
    if (v.pitch_deg == -45 && v.yaw_deg == 90) east_x += v.position.x();
  }
  EXPECT_LT(north_y, 0);
  EXPECT_LT(east_x, 0);
  EXPECT_THROW(oblique_grid(area(80, 80), 3, 30.0), ConfigError);
}

TEST(UniformNadir, ExactCountInsideTheFootprint) {
  for (std::size_t n : {1u, 7u, 50u, 569u}) {
    const InitialNetwork net = uniform_nadir(area(110, 110), n, 25.0);
    ASSERT_EQ(net.views.size(), n);
    for (const ViewPose& v : net.views) {
      EXPECT_LE(std::abs(v.position.x()), 55.0);
      EXPECT_LE(std::abs(v.position.y()), 55.0);
    }
  }
}

// A ball of unsafe space at the origin below a ceiling of 40 m.
class BallAirspace final : public Airspace {
 public:
  bool is_safe(const Vec3d& p) const override { return clearance(p) > 0; }
  double clearance(const Vec3d& p) const override { return std::min(p.norm() - 30.0, 40.0 - p.z()); }
  Box3d bounds() const override { return Box3d(Vec3d(-100, -100, 0), Vec3d(100, 100, 40)); }
  double ground_height(const Vec2d&) const override { return 0.0; }
  std::string description() const override { return "ball"; }
};

TEST(InitialViews, MovedIntoTheSafeAirspaceOrDropped) {
  const BallAirspace airspace;
  const InitialNetwork net = uniform_nadir(area(60, 60), 36, 25.0, &airspace);
  EXPECT_GT(net.moved, 0u);
  for (const ViewPose& v : net.views) EXPECT_TRUE(airspace.is_safe(v.position));
  EXPECT_EQ(net.views.size() + net.dropped, 36u);
  // Above the ceiling everywhere near the ball: views there are lowered or moved aside.
  ViewPose high;
  high.position = Vec3d(0, 0, 60);
  EXPECT_TRUE(make_safe(high, airspace));
  EXPECT_TRUE(airspace.is_safe(high.position));
}

TEST(InitialViewsConfig, SchemaBuildsEachPattern) {
  const Camera camera;
  auto bind = [](const std::string& yaml) {
    return bind_parameters(initial_views_schema(), parse_yaml_string(yaml, "test.yaml"), "initial_views");
  };
  const auto grid = make_initial_views(bind("pattern: nadir_grid\naltitude_m: 30\n"), area(50, 50), camera);
  const auto oblique = make_initial_views(bind("pattern: oblique_grid\naltitude_m: 30\n"), area(50, 50), camera);
  EXPECT_EQ(oblique.views.size(), grid.views.size());  // count 0: as many as the nadir grid
  EXPECT_EQ(make_initial_views(bind("pattern: uniform\ncount: 12\n"), area(50, 50), camera).views.size(), 12u);
  EXPECT_THROW(make_initial_views(bind("pattern: nadir_grid\ncount: 12\n"), area(50, 50), camera), ConfigError);
  EXPECT_THROW(bind("pattern: spiral\n"), ConfigError);
}

}  // namespace
}  // namespace reconplan
