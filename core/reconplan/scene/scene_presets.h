#pragma once
// Built-in scene presets: `town-small` (the default: a few buildings with every kind of overhang,
// small enough for a full plan in well under a minute on two cores) and scenes at the scale of
// the paper's synthetic benchmark (Smith et al. 2018, Table 1): ground extent, number of
// buildings and maximum height as there; the architecture is procedural, not a copy.
//
//   preset         area m²   buildings  max m  character
//   town-small       3,600        4     18.0   passage, bridge, canopies, balconies, pitched roofs
//   ny1-like         4,674       10     24.5   dense blocks, L/U footprints, fire-escape balconies
//   goth1-like      12,255        5     46.5   gable/hip halls, a tower, cloister, bridge, passage
//   ca1-like         6,490       11     16.0   low buildings, ~25 canopies
//   uk1-like        27,565        8     41.0   large L/U/courtyard blocks, hip roofs, a tower
//   oldcity-like    28,896       60     34.0   60 simple buildings with pitched roofs
//   goth1-dense     12,255        5     46.5   goth1-like refined to ≈1M triangles (GPU benchmarks)
//   district        10,000       20     30.0   mixed blocks; sized by scene.area_km2 (city-size runs)
#include <string>
#include <vector>

#include "reconplan/scene/urban_scene.h"

namespace reconplan {

/// The spec of a preset. Throws ConfigError "unknown scene preset 'x' (did you mean 'y'?);
/// available: ..." for an unknown name.
SceneSpec scene_preset(const std::string& name);
/// All preset names, the default first.
std::vector<std::string> scene_preset_names();
/// The spec grown or shrunk to `area_km2` (> 0) at the same density: building count, lots and
/// features scale with the area; area_km2 ≤ 0 returns the spec unchanged.
SceneSpec scaled_scene(SceneSpec spec, double area_km2);
/// One line describing the preset (for `reconplan scene --list`).
std::string scene_preset_summary(const std::string& name);

}  // namespace reconplan
