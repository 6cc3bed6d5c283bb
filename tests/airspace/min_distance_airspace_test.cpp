#include "reconplan/airspace/min_distance_airspace.h"

#include <random>

#include <gtest/gtest.h>

#include "../optimize/tight_scene.h"
#include "reconplan/config/config_node.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

using test::tight_block;

MinDistanceAirspace block_airspace() { return MinDistanceAirspace(tight_block(), MinDistanceAirspaceOptions{}); }

TEST(MinDistanceAirspace, FlatGroundClearanceIsTheNearestConstraint) {
  MinDistanceAirspaceOptions o;  // 2.5 m to surfaces, floor 2.5, ceiling 120, margin 10
  const MinDistanceAirspace a(test::ground_mesh(0, 100), o);
  EXPECT_NEAR(a.ground_height(Vec2d(50, 50)), 0.0, 1e-9);
  // At 30 m over the middle: surface 27.5 m, floor 27.5 m, ceiling 90 m, bounds 60 m away.
  EXPECT_NEAR(a.clearance(Vec3d(50, 50, 30)), 27.5, 1e-6);
  // Near the ceiling.
  EXPECT_NEAR(a.clearance(Vec3d(50, 50, 119)), 1.0, 1e-6);
  // Near the margin of the bounds: 100 + 10 m.
  EXPECT_NEAR(a.clearance(Vec3d(108, 50, 30)), 2.0, 1e-6);
  EXPECT_FALSE(a.is_safe(Vec3d(50, 50, 2.0)));    // below the floor / too close to the ground
  EXPECT_FALSE(a.is_safe(Vec3d(50, 50, 121.0)));  // above the ceiling
  EXPECT_FALSE(a.is_safe(Vec3d(111, 50, 30.0)));  // beyond the margin
  EXPECT_TRUE(a.is_safe(Vec3d(-9, 50, 30.0)));    // inside the margin
  const Box3d b = a.bounds();
  EXPECT_NEAR(b.min().x(), -10.0, 1e-6);
  EXPECT_NEAR(b.max().y(), 110.0, 1e-6);
  EXPECT_NEAR(b.min().z(), 2.5, 1e-6);
  EXPECT_NEAR(b.max().z(), 120.0, 1e-6);
}

TEST(MinDistanceAirspace, BuildingsKeepTheirMinimumDistanceAndInteriorsAreUnsafe) {
  const MinDistanceAirspace a = block_airspace();
  // Inside a box, far from its walls: unsafe although no surface is within 2.5 m.
  EXPECT_TRUE(a.is_inside_solid(Vec3d(18, 18, 10)));
  EXPECT_FALSE(a.is_safe(Vec3d(18, 18, 10)));
  EXPECT_LT(a.clearance(Vec3d(18, 18, 10)), 0.0);
  // In the 8 m street between two boxes: 1 m from a wall is unsafe, the centre line is safe.
  EXPECT_FALSE(a.is_safe(Vec3d(27, 18, 10)));
  EXPECT_TRUE(a.is_safe(Vec3d(30, 18, 10)));
  EXPECT_NEAR(a.clearance(Vec3d(30, 18, 10)), 4.0 - 2.5, 1e-4);
  // Just over a roof.
  EXPECT_FALSE(a.is_safe(Vec3d(18, 18, 21)));
  EXPECT_TRUE(a.is_safe(Vec3d(18, 18, 23)));
  EXPECT_NEAR(a.clearance(Vec3d(18, 18, 23)), 0.5, 1e-4);
  // Ground under the block is flat: the buildings do not raise the floor.
  EXPECT_NEAR(a.ground_height(Vec2d(18, 18)), 0.0, 1e-9);
}

TEST(MinDistanceAirspace, ClearanceIsALowerBoundOnTheDistanceToTheUnsafeRegion) {
  const MinDistanceAirspace a = block_airspace();
  const Box3d b = a.bounds();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(b.min().x(), b.max().x()), uy(b.min().y(), b.max().y()), uz(0.0, 40.0);
  std::normal_distribution<double> n(0.0, 1.0);
  int tested = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3d p(ux(rng), uy(rng), uz(rng));
    const double c = a.clearance(p);
    if (c <= 0.0) continue;
    ++tested;
    Vec3d dir(n(rng), n(rng), n(rng));
    dir.normalize();
    const Vec3d q = p + dir * (0.999 * c);
    EXPECT_TRUE(a.is_safe(q)) << "clearance " << c << " at " << p.transpose() << " but " << q.transpose()
                              << " is unsafe";
  }
  EXPECT_GT(tested, 500);
}

TEST(MinDistanceAirspace, SegmentsThroughBuildingsAreUnsafe) {
  const MinDistanceAirspace a = block_airspace();
  EXPECT_FALSE(a.is_segment_safe(Vec3d(5, 18, 10), Vec3d(55, 18, 10)));   // through two boxes
  EXPECT_TRUE(a.is_segment_safe(Vec3d(5, 18, 30), Vec3d(55, 18, 30)));    // over them
  EXPECT_TRUE(a.is_segment_safe(Vec3d(30, 5, 10), Vec3d(30, 55, 10)));    // along the street
  EXPECT_FALSE(a.is_segment_safe(Vec3d(30, 5, 10), Vec3d(27.5, 55, 10)));  // drifting into a wall
  EXPECT_FALSE(a.is_segment_safe(Vec3d(18, 18, 10), Vec3d(18, 18, 10)));   // a point inside
  EXPECT_TRUE(a.is_segment_safe(Vec3d(30, 30, 10), Vec3d(30, 30, 10)));
}

TEST(MinDistanceAirspace, RejectsBadOptionsAndEmptyProxies) {
  MinDistanceAirspaceOptions o;
  o.floor_above_ground_m = 130;
  EXPECT_THROW(MinDistanceAirspace(tight_block(), o), ConfigError);
  o = {};
  o.min_distance_m = -1;
  EXPECT_THROW(MinDistanceAirspace(tight_block(), o), ConfigError);
  EXPECT_THROW(MinDistanceAirspace(TriangleMesh{}, MinDistanceAirspaceOptions{}), InputError);
}

TEST(AirspaceSchema, DefaultsMatchTheOptionsAndTheModelKeyIsOpen) {
  const ParameterSchema schema = airspace_schema();
  const ParamSpec* model = schema.find("model");
  ASSERT_NE(model, nullptr);
  EXPECT_EQ(model->choices, (std::vector<std::string>{"min_distance", "height_map"}));
  const ParameterSet p = default_parameters(schema, "airspace");
  EXPECT_EQ(p.get_string("model"), "min_distance");
  const MinDistanceAirspaceOptions o = min_distance_airspace_options(p);
  const MinDistanceAirspaceOptions d;
  EXPECT_EQ(o.min_distance_m, d.min_distance_m);
  EXPECT_EQ(o.ceiling_above_ground_m, d.ceiling_above_ground_m);
  EXPECT_EQ(o.floor_above_ground_m, d.floor_above_ground_m);
  EXPECT_EQ(o.bounds_margin_m, d.bounds_margin_m);
}

TEST(AirspaceSchema, InconsistentFloorAndCeilingIsAConfigErrorAtTheKey) {
  ConfigNode node = ConfigNode::map(SourceLocation{"test.yaml", 1, 1});
  node.set("floor_above_ground_m", ConfigNode::scalar("50", SourceLocation{"test.yaml", 2, 25}));
  node.set("ceiling_above_ground_m", ConfigNode::scalar("40", SourceLocation{"test.yaml", 3, 27}));
  const ParameterSet p = bind_parameters(airspace_schema(), node, "airspace");
  try {
    min_distance_airspace_options(p);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test.yaml:3:27"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("floor_above_ground_m"), std::string::npos) << e.what();
  }
  ConfigNode bad = ConfigNode::map(SourceLocation{"test.yaml", 1, 1});
  bad.set("min_distanc_m", ConfigNode::scalar("3", SourceLocation{"test.yaml", 2, 3}));
  EXPECT_THROW(bind_parameters(airspace_schema(), bad, "airspace"), ConfigError);
}

}  // namespace
}  // namespace reconplan
