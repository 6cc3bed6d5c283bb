#pragma once
// The `scene:` section of a configuration (configs/default.yaml; docs/parameters.md lists its keys).
#include <cstdint>
#include <string>

#include "reconplan/config/parameters.h"
#include "reconplan/scene/urban_scene.h"

namespace reconplan {

struct SceneOptions {
  std::string preset = "town-small";  ///< built-in procedural scene
  std::uint64_t seed = 1;             ///< seed of the procedural generator
  std::string mesh;                   ///< a mesh file instead of the preset (relative to the config file)
  double tessellation_m = 0.0;        ///< > 0: refine until no edge is longer; 0 keeps the preset's
  double area_km2 = 0.0;              ///< > 0: the preset scaled to this ground area; 0: as is
};
ParameterSchema scene_schema();

/// The scene a bound `scene:` section describes: the preset's generated scene, or the user's mesh
/// (read and validated; no buildings or labels). Throws ConfigError / InputError naming the key
/// or file.
UrbanScene make_scene(const ParameterSet& params);

}  // namespace reconplan
