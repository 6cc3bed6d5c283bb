#include "reconplan/scene/scene_presets.h"

#include <algorithm>

#include "reconplan/config/parameters.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

struct Preset {
  std::string summary;
  SceneSpec spec;
};

SceneSpec town_small() {
  SceneSpec s;
  s.name = "town-small";
  s.area_m2 = 3600.0;
  s.buildings = 4;
  s.min_height_m = 8.0;
  s.max_height_m = 18.0;
  s.street_width_m = 8.0;
  s.min_fill = 0.5;
  s.max_fill = 0.75;
  s.weight_rectangle = 1.0;
  s.weight_l_shape = 0.5;
  s.weight_flat = 1.0;
  s.weight_gable = 1.0;
  s.weight_hip = 0.7;
  s.passages = 1;
  s.bridges = 1;
  s.attached_canopies = 2;
  s.balcony_stacks = 1;
  return s;
}

SceneSpec ny1_like() {
  SceneSpec s;
  s.name = "ny1-like";
  s.area_m2 = 4674.0;
  s.buildings = 10;
  s.empty_lots = 2;
  s.min_height_m = 10.0;
  s.max_height_m = 24.5;
  s.street_width_m = 5.0;
  s.min_fill = 0.65;
  s.max_fill = 0.9;
  s.weight_rectangle = 1.0;
  s.weight_l_shape = 0.6;
  s.weight_u_shape = 0.3;
  s.weight_flat = 3.0;
  s.weight_gable = 0.3;
  s.weight_hip = 0.2;
  s.towers = 1;
  s.passages = 1;
  s.attached_canopies = 2;
  s.balcony_stacks = 5;
  return s;
}

SceneSpec goth1_like() {
  SceneSpec s;
  s.name = "goth1-like";
  s.area_m2 = 12255.0;
  s.buildings = 5;
  s.empty_lots = 1;
  s.min_height_m = 12.0;
  s.max_height_m = 46.5;
  s.street_width_m = 10.0;
  s.min_fill = 0.6;
  s.max_fill = 0.85;
  s.weight_rectangle = 1.0;
  s.weight_courtyard = 0.5;
  s.weight_flat = 0.3;
  s.weight_gable = 1.0;
  s.weight_hip = 0.5;
  s.towers = 1;
  s.passages = 1;
  s.bridges = 1;
  s.attached_canopies = 1;
  s.freestanding_canopies = 1;
  return s;
}

SceneSpec ca1_like() {
  SceneSpec s;
  s.name = "ca1-like";
  s.area_m2 = 6490.0;
  s.buildings = 11;
  s.empty_lots = 5;
  s.min_height_m = 5.0;
  s.max_height_m = 16.0;
  s.street_width_m = 6.0;
  s.min_fill = 0.5;
  s.max_fill = 0.75;
  s.weight_rectangle = 1.0;
  s.weight_l_shape = 0.4;
  s.weight_flat = 1.0;
  s.weight_gable = 0.5;
  s.weight_hip = 0.5;
  s.passages = 1;
  s.bridges = 1;
  s.attached_canopies = 17;
  s.freestanding_canopies = 8;
  return s;
}

SceneSpec uk1_like() {
  SceneSpec s;
  s.name = "uk1-like";
  s.area_m2 = 27565.0;
  s.buildings = 8;
  s.empty_lots = 1;
  s.min_height_m = 10.0;
  s.max_height_m = 41.0;
  s.street_width_m = 10.0;
  s.min_fill = 0.6;
  s.max_fill = 0.85;
  s.weight_rectangle = 1.0;
  s.weight_l_shape = 0.7;
  s.weight_u_shape = 0.7;
  s.weight_courtyard = 0.8;
  s.weight_flat = 0.5;
  s.weight_gable = 0.5;
  s.weight_hip = 1.0;
  s.towers = 1;
  s.passages = 1;
  s.bridges = 1;
  s.attached_canopies = 2;
  s.freestanding_canopies = 1;
  s.balcony_stacks = 2;
  return s;
}

SceneSpec oldcity_like() {
  SceneSpec s;
  s.name = "oldcity-like";
  s.area_m2 = 28896.0;
  s.buildings = 60;
  s.empty_lots = 4;
  s.min_height_m = 8.0;
  s.max_height_m = 34.0;
  s.street_width_m = 6.0;
  s.min_fill = 0.55;
  s.max_fill = 0.85;
  s.weight_flat = 0.2;
  s.weight_gable = 1.0;
  s.weight_hip = 0.8;
  return s;
}

/// A city district of mixed blocks at old-city density (about 2,000 buildings per km²); its size is
/// the `scene.area_km2` parameter (0.01 km² as the preset), for the city-size benchmarks.
SceneSpec district() {
  SceneSpec s;
  s.name = "district";
  s.area_m2 = 10000.0;
  s.buildings = 20;
  s.empty_lots = 2;
  s.min_height_m = 8.0;
  s.max_height_m = 30.0;
  s.street_width_m = 8.0;
  s.min_fill = 0.55;
  s.max_fill = 0.85;
  s.weight_rectangle = 1.0;
  s.weight_l_shape = 0.4;
  s.weight_u_shape = 0.2;
  s.weight_courtyard = 0.2;
  s.weight_flat = 1.0;
  s.weight_gable = 1.0;
  s.weight_hip = 0.6;
  s.towers = 1;
  s.passages = 1;
  s.attached_canopies = 2;
  s.freestanding_canopies = 1;
  s.balcony_stacks = 2;
  return s;
}

SceneSpec goth1_dense() {
  SceneSpec s = goth1_like();
  s.name = "goth1-dense";
  s.tessellation_m = 0.5;
  return s;
}

const std::vector<std::pair<std::string, Preset>>& presets() {
  static const std::vector<std::pair<std::string, Preset>> table = {
      {"town-small", {"default: 4 buildings, passage, bridge, canopies, balconies, pitched roofs", town_small()}},
      {"ny1-like", {"NY-1 scale: dense blocks, L/U footprints, fire-escape balconies, a setback tower", ny1_like()}},
      {"goth1-like", {"GOTH-1 scale: gable/hip halls, a 46.5 m tower, cloister, bridge, passage", goth1_like()}},
      {"ca1-like", {"CA-1 scale: low buildings with about 25 canopies", ca1_like()}},
      {"uk1-like", {"UK-1 scale: large L/U/courtyard blocks, hip roofs, a tower", uk1_like()}},
      {"oldcity-like", {"Old-City scale: 60 simple buildings with pitched roofs", oldcity_like()}},
      {"goth1-dense", {"goth1-like refined to about 1M triangles, for GPU benchmarks", goth1_dense()}},
      {"district", {"mixed city district, 20 buildings per hectare; size with scene.area_km2 (0.01, 0.1, 1)", district()}},
  };
  return table;
}

const Preset& find_preset(const std::string& name) {
  for (const auto& [key, preset] : presets())
    if (key == name) return preset;
  const std::vector<std::string> names = scene_preset_names();
  std::string message = "unknown scene preset '" + name + "'";
  const std::string near = nearest_match(name, names);
  if (!near.empty()) message += " (did you mean '" + near + "'?)";
  message += "; available:";
  for (const auto& n : names) message += " " + n;
  throw ConfigError(message);
}

}  // namespace

SceneSpec scene_preset(const std::string& name) { return find_preset(name).spec; }

std::string scene_preset_summary(const std::string& name) { return find_preset(name).summary; }

std::vector<std::string> scene_preset_names() {
  std::vector<std::string> names;
  for (const auto& [key, preset] : presets()) names.push_back(key);
  return names;
}

SceneSpec scaled_scene(SceneSpec spec, double area_km2) {
  if (!(area_km2 > 0.0)) return spec;
  const double factor = area_km2 * 1e6 / spec.area_m2;
  const auto scale = [&](int n, int at_least) { return std::max(at_least, static_cast<int>(std::lround(n * factor))); };
  spec.area_m2 = area_km2 * 1e6;
  spec.buildings = scale(spec.buildings, 1);
  spec.empty_lots = scale(spec.empty_lots, 0);
  spec.towers = scale(spec.towers, 0);
  spec.passages = scale(spec.passages, 0);
  spec.bridges = scale(spec.bridges, 0);
  spec.attached_canopies = scale(spec.attached_canopies, 0);
  spec.freestanding_canopies = scale(spec.freestanding_canopies, 0);
  spec.balcony_stacks = scale(spec.balcony_stacks, 0);
  return spec;
}

}  // namespace reconplan
