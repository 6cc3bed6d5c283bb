#include "reconplan/scene/scene_config.h"

#include <filesystem>

#include "reconplan/config/option_schema.h"
#include "reconplan/io/mesh_io.h"
#include "reconplan/scene/mesh_refinement.h"
#include "reconplan/scene/scene_presets.h"
#include "reconplan/util/error.h"

namespace reconplan {

namespace {

const OptionSchema<SceneOptions>& scene_option_schema() {
  static const OptionSchema<SceneOptions> schema = [] {
    using O = SceneOptions;
    OptionSchema<O> s;
    s.field("preset", &O::preset).one_of(scene_preset_names()).describe("built-in procedural scene (reconplan scene --list)");
    s.field("seed", &O::seed).describe("seed of the procedural generator");
    s.field("mesh", &O::mesh).describe("mesh file (OBJ, PLY, OFF) used instead of the preset; relative to the config file");
    s.field("tessellation_m", &O::tessellation_m).min(0.0).with_unit("m")
        .describe("refine until no edge is longer (dense benchmark meshes); 0 keeps the preset's value");
    s.field("area_km2", &O::area_km2).range(0.0, 100.0).with_unit("km2")
        .describe("> 0: the preset grown or shrunk to this ground area at its density (e.g. district at 0.01, 0.1, 1); "
                  "0: as is");
    s.rule("area_km2", [](const O& o) {
      return !o.mesh.empty() && o.area_km2 > 0.0 ? "area_km2 scales a preset; it cannot resize a mesh" : std::string();
    });
    s.rule("tessellation_m", [](const O& o) {
      return o.tessellation_m > 0.0 && o.tessellation_m < 0.05 ? "must be 0 (off) or ≥ 0.05 m" : std::string();
    });
    return s;
  }();
  return schema;
}

}  // namespace

ParameterSchema scene_schema() { return scene_option_schema().schema(); }

namespace {

UrbanScene scene_from_mesh(const SceneOptions& options, const ParameterSet& params) {
  std::filesystem::path path = options.mesh;
  const SourceLocation where = params.location("mesh");
  // A path written in a config file is relative to that file (not for --set or defaults).
  if (path.is_relative() && where.line > 0) path = std::filesystem::path(where.file).parent_path() / path;
  if (!std::filesystem::exists(path))
    params.fail("mesh", "mesh file '" + path.string() + "' does not exist (paths are relative to the config file)");
  UrbanScene scene;
  scene.preset = "mesh:" + path.string();
  scene.mesh = read_mesh(path);
  validate_mesh(scene.mesh, path.string());
  if (options.tessellation_m > 0.0) {
    scene.mesh.vertex_colors.clear();
    scene::refine_mesh_to_edge_length(scene.mesh, options.tessellation_m);
  }
  const Box3f box = bounding_box(scene.mesh);
  scene.extent = box.cast<double>();
  scene.area_m2 = static_cast<double>(box.sizes().x()) * static_cast<double>(box.sizes().y());
  return scene;
}

}  // namespace

UrbanScene make_scene(const ParameterSet& params) {
  const SceneOptions options = scene_option_schema().read(params);
  if (!options.mesh.empty()) return scene_from_mesh(options, params);
  SceneSpec spec = scaled_scene(scene_preset(options.preset), options.area_km2);
  if (options.tessellation_m > 0.0) spec.tessellation_m = options.tessellation_m;
  return generate_scene(spec, options.seed);
}

}  // namespace reconplan
