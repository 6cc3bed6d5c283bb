// Initial networks on terrain (issue 16): the altitude is above the ground below each view, and
// the area of interest keeps only the views looking into it.
#include <gtest/gtest.h>

#include "../airspace/height_field_mesh.h"
#include "reconplan/airspace/min_distance_airspace.h"
#include "reconplan/planning/initial_views.h"

namespace reconplan {
namespace {

/// A slope rising 1 m per metre eastwards over 200 m × 100 m, as a height field mesh.
TriangleMesh slope_mesh() { return test::height_field_mesh(21, 11, 10.f, [](float x, float) { return x; }); }

TEST(InitialViewsOnTerrain, NadirGridFliesItsAltitudeAboveTheGroundBelow) {
  const TriangleMesh mesh = slope_mesh();
  const MinDistanceAirspace airspace(mesh, MinDistanceAirspaceOptions{});
  NetworkArea area;
  area.bounds = bounding_box(mesh).cast<double>();
  NadirGridOptions o;
  o.altitude_m = 30;
  const InitialNetwork net = nadir_grid(area, Camera{}, o, &airspace);
  ASSERT_GT(net.views.size(), 20u);
  EXPECT_EQ(net.dropped, 0u);
  for (const ViewPose& v : net.views) {
    const double ground = std::clamp(v.position.x(), 0.0, 200.0);  // the slope's height
    EXPECT_NEAR(v.position.z() - ground, 30.0, 0.5) << v.position.transpose();
  }
}

TEST(InitialViewsOnTerrain, AreaOfInterestKeepsTheViewsLookingIntoIt) {
  const TriangleMesh mesh = slope_mesh();
  NetworkArea area;
  area.bounds = bounding_box(mesh).cast<double>();
  const InitialNetwork all = uniform_nadir(area, 200, 30.0);
  area.inside = [](const Vec2d& xy) { return xy.x() < 50.0; };
  const InitialNetwork some = uniform_nadir(area, 200, 30.0);
  EXPECT_LT(some.views.size(), all.views.size() / 3);
  EXPECT_GT(some.views.size(), 0u);
  for (const ViewPose& v : some.views) EXPECT_LT(v.position.x(), 50.0);
  NadirGridOptions o;
  o.altitude_m = 30;
  for (const ViewPose& v : nadir_grid(area, Camera{}, o).views) EXPECT_LT(v.position.x(), 50.0);
}

}  // namespace
}  // namespace reconplan
