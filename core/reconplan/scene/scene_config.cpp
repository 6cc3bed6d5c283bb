#include "reconplan/scene/scene_config.h"

#include <filesystem>

#include "reconplan/geometry/mesh_io.h"
#include "reconplan/scene/mesh_refinement.h"
#include "reconplan/scene/scene_presets.h"
#include "reconplan/util/error.h"

namespace reconplan {

ParameterSchema scene_schema() {
  ParameterSchema s;
  s.text("preset", "town-small").one_of(scene_preset_names()).describe("built-in procedural scene (reconplan scene --list)");
  s.integer("seed", 1).min(0).describe("seed of the procedural generator");
  s.text("mesh", "").describe("mesh file (OBJ, PLY, OFF) used instead of the preset; relative to the config file");
  s.real("tessellation_m", 0.0).min(0.0).with_unit("m").describe(
      "refine until no edge is longer (dense benchmark meshes); 0 keeps the preset's value");
  s.real("area_km2", 0.0).range(0.0, 100.0).with_unit("km2").describe(
      "> 0: the preset grown or shrunk to this ground area at its density (e.g. district at 0.01, 0.1, 1); 0: as is");
  return s;
}

namespace {

UrbanScene scene_from_mesh(const ParameterSet& params) {
  std::filesystem::path path = params.get_string("mesh");
  const SourceLocation where = params.location("mesh");
  // A path written in a config file is relative to that file (not for --set or defaults).
  if (path.is_relative() && where.line > 0) path = std::filesystem::path(where.file).parent_path() / path;
  if (!std::filesystem::exists(path))
    params.fail("mesh", "mesh file '" + path.string() + "' does not exist (paths are relative to the config file)");
  UrbanScene scene;
  scene.preset = "mesh:" + path.string();
  scene.mesh = read_mesh(path);
  validate_mesh(scene.mesh, path.string());
  const double tessellation = params.get_real("tessellation_m");
  if (tessellation > 0.0) {
    if (tessellation < 0.05) params.fail("tessellation_m", "must be 0 (off) or ≥ 0.05 m");
    scene.mesh.vertex_colors.clear();
    scene::refine_mesh_to_edge_length(scene.mesh, tessellation);
  }
  const Box3f box = bounding_box(scene.mesh);
  scene.extent = box.cast<double>();
  scene.area_m2 = static_cast<double>(box.sizes().x()) * static_cast<double>(box.sizes().y());
  return scene;
}

}  // namespace

UrbanScene make_scene(const ParameterSet& params) {
  if (!params.get_string("mesh").empty()) {
    if (params.get_real("area_km2") > 0.0) params.fail("area_km2", "area_km2 scales a preset; it cannot resize a mesh");
    return scene_from_mesh(params);
  }
  SceneSpec spec = scaled_scene(scene_preset(params.get_string("preset")), params.get_real("area_km2"));
  const double tessellation = params.get_real("tessellation_m");
  if (tessellation > 0.0) {
    if (tessellation < 0.05) params.fail("tessellation_m", "must be 0 (off) or ≥ 0.05 m");
    spec.tessellation_m = tessellation;
  }
  return generate_scene(spec, static_cast<std::uint64_t>(params.get_int("seed")));
}

}  // namespace reconplan
