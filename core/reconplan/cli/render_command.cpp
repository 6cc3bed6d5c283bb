// `reconplan render`: benchmark images of the config's scene (its ground truth: a preset's mesh or
// `scene.mesh`) from a view set, for reconstruction with COLMAP (docs/benchmark.md):
//   reconplan render --views out/plan/views.csv --scale 0.25 -o out/render
// writes images/view_NNNNN.png (grey, solid noise texture, Lambert + ambient shading),
// sparse/{cameras,images,points3D}.txt (the COLMAP model of the known poses), views.csv, and
// render.json (camera, texture, timing).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "reconplan/benchmark/colmap_model.h"
#include "reconplan/benchmark/render_backend.h"
#include "reconplan/benchmark/scene_renderer.h"
#include "reconplan/cli/command.h"
#include "reconplan/cli/common.h"
#include "reconplan/io/view_io.h"
#include "reconplan/pipeline/camera_section.h"
#include "reconplan/scene/scene_config.h"
#include "reconplan/util/error.h"
#include "reconplan/util/text_file.h"
#include "reconplan/util/progress.h"

namespace reconplan::cli {
namespace {

struct RenderCommandOptions {
  ConfigOptions config;
  std::string views;
  std::string output_dir = "out/render";
  std::string backend = "cpu";
  double scale = 1.0;
  RenderOptions render;
  std::size_t first = 0;
  std::size_t count = 0;   ///< 0 = all from `first`
};

int run_render(RenderCommandOptions o) {
  const ConfigNode root = load_config_from_options(o.config);
  static const ConfigNode kNull;
  const auto section = [&](const char* key) -> const ConfigNode& {
    const ConfigNode* n = root.find(key);
    return n ? *n : kNull;
  };
  const std::vector<ViewPose> all_views = read_views(o.views);
  if (all_views.empty()) throw InputError("render: '" + o.views + "' has no views");
  if (o.first >= all_views.size()) {
    throw InputError("render: --first " + std::to_string(o.first) + " but '" + o.views + "' has only " +
                     std::to_string(all_views.size()) + " views");
  }
  const std::size_t last = o.count ? std::min(all_views.size(), o.first + o.count) : all_views.size();

  const Camera camera = scaled_camera(
      camera_from_parameters(bind_parameters(camera_schema(), section("camera"), "camera")), o.scale);
  UrbanScene scene = make_scene(bind_parameters(scene_schema(), section("scene"), "scene"));
  const PluginRegistry registry = discover_plugins(o.config, root);
  const auto start = std::chrono::steady_clock::now();
  auto caster = make_render_backend(registry, std::move(scene.mesh), camera, o.backend);
  o.render.texture.seed = root.find("seed") ? static_cast<std::uint64_t>(root.at("seed").as_int()) : 1;
  const SceneRenderer renderer(caster->backend, caster->mesh, o.render);

  const std::filesystem::path out = o.output_dir;
  std::filesystem::create_directories(out / "images");
  spdlog::info("render: {} views of '{}' at {} x {} px with {}", last - o.first, scene.preset, camera.width_px,
               camera.height_px, caster->backend->description());
  Progress progress("render", last - o.first);
  for (std::size_t v = o.first; v < last; ++v) {
    write_png(out / "images" / rendered_image_name(v), renderer.render(camera, all_views[v]));
    progress.update(v - o.first + 1);
  }
  progress.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // The model lists every view of the file, so image ids stay the view indices + 1 even when only
  // a range was rendered (render the rest into the same directory later).
  write_colmap_model(out / "sparse", camera, all_views);
  write_views(out / "views.csv", all_views);
  const nlohmann::json info = {
      {"scene", scene.preset}, {"views_file", o.views}, {"views", all_views.size()},
      {"rendered", {o.first, last}}, {"seconds", seconds},
      {"camera", {{"width_px", camera.width_px}, {"height_px", camera.height_px},
                  {"focal_length_px", camera.focal_length_px()}, {"scale", o.scale}}},
      {"texture", {{"base_period_m", o.render.texture.base_period_m}, {"octaves", o.render.texture.octaves},
                   {"persistence", o.render.texture.persistence}, {"seed", o.render.texture.seed}}},
      {"backend", caster->backend->description()}};
  write_json_file(out / "render.json", info);
  std::printf("rendered %zu images in %.1f s into %s (COLMAP model in %s)\n", last - o.first, seconds,
              (out / "images").string().c_str(), (out / "sparse").string().c_str());
  return 0;
}

const CommandRegistration kRender{
    "render", "Render benchmark images (noise texture) of the scene's ground truth from a view set, with the COLMAP model",
    60, [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<RenderCommandOptions>();
      add_config_options(sub, o->config);
      sub.add_option("--views", o->views, "View set (.csv or .json, e.g. a plan's views.csv)")->required();
      sub.add_option("-o,--output", o->output_dir, "Output directory (default out/render)");
      sub.add_option("--scale", o->scale, "Image size relative to the config's camera, (0, 1]");
      sub.add_option("--first", o->first, "First view to render (index into the view set)");
      sub.add_option("--count", o->count, "Views to render from --first (0 = all)");
      sub.add_option("--backend", o->backend, "Backend plugin that casts the rays (default cpu)");
      sub.add_option("--texture-period", o->render.texture.base_period_m, "Wavelength of the coarsest noise octave, m")
          ->check(CLI::PositiveNumber);
      sub.add_option("--octaves", o->render.texture.octaves, "Noise octaves (each halves the wavelength)")
          ->check(CLI::Range(1, 24));
      sub.add_option("--ambient", o->render.ambient, "Ambient share of the light, [0, 1]")->check(CLI::Range(0.0, 1.0));
      return [o] { return run_render(*o); };
    }};

}  // namespace
}  // namespace reconplan::cli
