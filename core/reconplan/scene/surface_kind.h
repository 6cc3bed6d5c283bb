#pragma once
// What each triangle of a generated scene is, so later stages can treat surfaces differently
// (e.g. sample only what a camera can see: the base of the ground slab never can).
#include <cstdint>

namespace reconplan {

enum class SurfaceKind : std::uint8_t {
  Ground,      ///< top of the ground slab (streets, yards, courtyards)
  GroundBase,  ///< sides and bottom of the ground slab: closes the solid, invisible in reality
  Wall,        ///< building facades, passage walls, tower walls
  Roof,        ///< flat and pitched roofs
  Overhang,    ///< canopies and their posts, balconies, bridges, passage ceilings
};

const char* surface_kind_name(SurfaceKind kind);

}  // namespace reconplan
