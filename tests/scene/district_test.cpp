// The district preset sized by scene.area_km2 (issue 16, city-size benchmarks).
#include <gtest/gtest.h>

#include "reconplan/config/config_node.h"
#include "reconplan/scene/scene_config.h"
#include "reconplan/scene/scene_presets.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

TEST(District, ScalesAreaAndBuildingsAtTheSameDensity) {
  const SceneSpec base = scene_preset("district");
  const SceneSpec big = scaled_scene(base, 0.1);
  EXPECT_DOUBLE_EQ(big.area_m2, 1e5);
  EXPECT_EQ(big.buildings, base.buildings * 10);
  EXPECT_EQ(big.empty_lots, base.empty_lots * 10);
  EXPECT_EQ(scaled_scene(base, 0.0).buildings, base.buildings);  // 0: as is
  EXPECT_GE(scaled_scene(base, 1e-5).buildings, 1);
}

TEST(District, GeneratesTheAreaAskedFor) {
  const ParameterSet p = bind_parameters(scene_schema(), parse_yaml_string("preset: district\narea_km2: 0.02\n", "test.yaml"), "scene");
  const UrbanScene scene = make_scene(p);
  EXPECT_NEAR(scene.area_m2, 2e4, 20.0);  // the layout rounds the extent to whole centimetres of lots
  EXPECT_EQ(scene.buildings.size(), 40u);
  const ParameterSet mesh = bind_parameters(scene_schema(), parse_yaml_string("mesh: x.ply\narea_km2: 1\n", "test.yaml"), "scene");
  EXPECT_THROW(make_scene(mesh), ConfigError);
}

}  // namespace
}  // namespace reconplan
