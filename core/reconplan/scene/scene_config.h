#pragma once
// The `scene:` section of a configuration (configs/default.yaml):
//
//   key             type    default      meaning
//   preset          string  town-small   built-in procedural scene (reconplan scene --list)
//   seed            int     1            seed of the procedural generator
//   mesh            string  ""           a mesh file (OBJ, PLY, OFF) to use instead of the preset;
//                                        relative paths are relative to the config file
//   tessellation_m  real    0            > 0: refine the mesh until no edge is longer (dense
//                                        benchmark meshes); 0 keeps the preset's own value
#include "reconplan/config/parameters.h"
#include "reconplan/scene/urban_scene.h"

namespace reconplan {

ParameterSchema scene_schema();

/// The scene a bound `scene:` section describes: the preset's generated scene, or the user's mesh
/// (read and validated; no buildings or labels). Throws ConfigError / InputError naming the key
/// or file.
UrbanScene make_scene(const ParameterSet& params);

}  // namespace reconplan
