#include "reconplan/scene/scene_config.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "reconplan/config/config_node.h"
#include "reconplan/io/mesh_io.h"
#include "reconplan/scene/scene_presets.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

ParameterSet bind_yaml(const std::string& yaml, const std::string& file = "test.yaml") {
  return bind_parameters(scene_schema(), parse_yaml_string(yaml, file), "scene");
}

TEST(SceneConfig, DefaultsGiveTheDefaultPreset) {
  const UrbanScene s = make_scene(default_parameters(scene_schema(), "scene"));
  const UrbanScene expected = generate_scene(scene_preset("town-small"), 1);
  EXPECT_EQ(s.preset, "town-small");
  EXPECT_TRUE(s.mesh.vertices == expected.mesh.vertices);
  EXPECT_TRUE(s.mesh.triangles == expected.mesh.triangles);
}

TEST(SceneConfig, PresetSeedAndTessellationAreUsed) {
  const UrbanScene s = make_scene(bind_yaml("preset: ny1-like\nseed: 4\ntessellation_m: 3\n"));
  EXPECT_EQ(s.preset, "ny1-like");
  EXPECT_EQ(s.seed, 4u);
  EXPECT_GT(s.mesh.num_triangles(), generate_scene(scene_preset("ny1-like"), 4).mesh.num_triangles());
  EXPECT_EQ(count_bad_edges(s.mesh), 0u);
}

TEST(SceneConfig, UnknownPresetNamesTheNearestOne) {
  try {
    bind_yaml("preset: goth1-lik\n");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("test.yaml:1"), std::string::npos) << what;
    EXPECT_NE(what.find("goth1-like"), std::string::npos) << what;
  }
  EXPECT_THROW(make_scene(bind_yaml("tessellation_m: 0.01\n")), ConfigError);
}

TEST(SceneConfig, MeshPathIsRelativeToTheConfigFile) {
  const auto dir = std::filesystem::temp_directory_path() / "reconplan_scene_config_test";
  std::filesystem::create_directories(dir);
  const UrbanScene original = generate_scene(scene_preset("town-small"), 2);
  write_mesh(dir / "town.ply", original.mesh);
  {
    std::ofstream(dir / "config.yaml") << "mesh: town.ply\n";
  }
  const ParameterSet params = bind_parameters(scene_schema(), parse_yaml_file(dir / "config.yaml"), "scene");
  const UrbanScene loaded = make_scene(params);
  EXPECT_EQ(loaded.mesh.num_triangles(), original.mesh.num_triangles());
  EXPECT_TRUE(loaded.buildings.empty());
  EXPECT_TRUE(loaded.triangle_kinds.empty());
  EXPECT_NEAR(loaded.area_m2, original.area_m2, 1e-3 * original.area_m2);
  // Without labels nothing is dropped for sampling.
  EXPECT_EQ(sampling_mesh(loaded).num_triangles(), loaded.mesh.num_triangles());

  {
    std::ofstream(dir / "missing.yaml") << "mesh: nowhere.ply\n";
  }
  try {
    make_scene(bind_parameters(scene_schema(), parse_yaml_file(dir / "missing.yaml"), "scene"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.ply"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("missing.yaml:1"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace reconplan
