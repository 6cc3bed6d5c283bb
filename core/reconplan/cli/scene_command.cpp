// `reconplan scene`: writes a built-in procedural scene to a mesh file and prints its figures;
// `reconplan scene --list` lists the presets.
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "reconplan/cli/command.h"
#include "reconplan/io/mesh_io.h"
#include "reconplan/scene/scene_presets.h"
#include "reconplan/util/error.h"

namespace reconplan::cli {
namespace {

struct SceneOptions {
  std::string preset = "town-small";
  std::uint64_t seed = 1;
  std::string output;
  double tessellation_m = 0.0;
  bool ascii = false;
  bool list = false;
};

std::string overhang_counts(const UrbanScene& scene) {
  std::string out;
  for (OverhangKind kind : {OverhangKind::Bridge, OverhangKind::Passage, OverhangKind::AttachedCanopy,
                            OverhangKind::FreestandingCanopy, OverhangKind::Balcony}) {
    const std::size_t n = scene.count_overhangs(kind);
    if (n == 0) continue;
    std::string name = overhang_kind_name(kind);
    if (n != 1) name = name.back() == 'y' ? name.substr(0, name.size() - 1) + "ies" : name + "s";
    out += fmt::format("{}{} {}", out.empty() ? "" : ", ", n, name);
  }
  return out.empty() ? "none" : out;
}

int list_presets() {
  std::printf("%-14s %10s %9s %8s  %s\n", "preset", "area m2", "buildings", "max m", "description");
  for (const auto& name : scene_preset_names()) {
    const SceneSpec spec = scene_preset(name);
    std::printf("%-14s %10.0f %9d %8.1f  %s\n", name.c_str(), spec.area_m2, spec.buildings, spec.max_height_m,
                scene_preset_summary(name).c_str());
  }
  return 0;
}

int run_scene(const SceneOptions& options) {
  if (options.list) return list_presets();
  SceneSpec spec = scene_preset(options.preset);
  if (options.tessellation_m > 0.0) spec.tessellation_m = options.tessellation_m;
  spdlog::info("generating scene '{}' (seed {})", spec.name, options.seed);
  const UrbanScene scene = generate_scene(spec, options.seed);
  const Box3d& e = scene.extent;
  const double total = surface_area(scene.mesh);
  std::printf("scene       %s (seed %llu)\n", scene.preset.c_str(), static_cast<unsigned long long>(scene.seed));
  std::printf("area        %.1f m² (%.1f × %.1f m)\n", scene.area_m2, e.sizes().x(), e.sizes().y());
  std::printf("buildings   %zu (max height %.2f m)\n", scene.buildings.size(), scene.max_height_m());
  std::printf("overhangs   %s\n", overhang_counts(scene).c_str());
  const std::size_t bad_edges = count_bad_edges(scene.mesh);
  std::printf("triangles   %zu (%zu vertices, %s)\n", scene.mesh.num_triangles(), scene.mesh.num_vertices(),
              bad_edges == 0 ? "watertight" : fmt::format("NOT watertight: {} bad edges", bad_edges).c_str());
  std::printf("surface     %.1f m² (%.1f m² without the base of the ground slab)\n", total,
              surface_area(sampling_mesh(scene)));
  if (!options.output.empty()) {
    write_mesh(options.output, scene.mesh, options.ascii ? PlyEncoding::Ascii : PlyEncoding::BinaryLittleEndian);
    std::printf("written     %s\n", options.output.c_str());
  }
  return 0;
}

const CommandRegistration registration(
    "scene", "Write a built-in procedural urban scene to a mesh file and print its statistics", 30,
    [](CLI::App& app) -> std::function<int()> {
      auto options = std::make_shared<SceneOptions>();
      app.add_option("--preset,-p", options->preset, "Scene preset (see --list)")->capture_default_str();
      app.add_option("--seed,-s", options->seed, "Seed of the generator")->capture_default_str();
      app.add_option("-o,--output", options->output, "Mesh file to write (.ply, .obj or .off)");
      app.add_option("--tessellation-m", options->tessellation_m,
                     "Refine until no edge is longer than this (m); 0 keeps the preset's value")
          ->check(CLI::NonNegativeNumber);
      app.add_flag("--ascii", options->ascii, "Write PLY as ASCII instead of binary");
      app.add_flag("--list", options->list, "List the presets and exit");
      return [options] { return run_scene(*options); };
    });

}  // namespace
}  // namespace reconplan::cli
