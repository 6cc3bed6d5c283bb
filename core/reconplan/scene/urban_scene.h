#pragma once
// Procedural urban scenes: the built-in ground truth (and default proxy) of reconplan.
//
// A scene is a ground slab with buildings on a jittered grid of lots, separated by streets:
// rectangular, L-, U- and courtyard footprints; flat, gable and hip roofs; towers on flat roofs;
// and structures that a 2.5D height map cannot represent: canopies on posts (free-standing or
// attached to a facade), balconies, through-passages at ground level and bridges between
// buildings. Every dimension is snapped to 5 cm.
//
// Watertightness. The mesh is ONE closed, consistently outward-oriented 2-manifold: the union of
// all parts is built exactly, without overlapping solids. The ground's top face has the buildings'
// and posts' footprints cut out and the walls start at those cut edges; a tower stands in a hole
// of its base's roof; a bridge, canopy or balcony ends in an opening of the wall it is attached
// to; posts end in holes of the canopy's underside. Every edge is therefore shared by exactly two
// triangles of opposite orientation (geometry/mesh.h: is_watertight), the signed volume is the
// volume of the solid, and nothing lies hidden inside another part. The slab's sides and bottom
// (SurfaceKind::GroundBase) close the solid but can never be seen: sampling_mesh() drops them.
//
// Determinism. generate_scene(spec, seed) uses std::mt19937_64 with its own distributions
// (scene_random.h), so a (spec, seed) pair gives a bit-identical mesh on every platform.
#include <cstdint>
#include <string>
#include <vector>

#include "reconplan/geometry/mesh.h"
#include "reconplan/scene/surface_kind.h"

namespace reconplan {

enum class FootprintShape { Rectangle, LShape, UShape, Courtyard };
enum class RoofType { Flat, Gable, Hip };
const char* footprint_shape_name(FootprintShape shape);
const char* roof_type_name(RoofType roof);

/// What a scene is made of. Preset values: scene_presets.h. check() names the first bad field.
struct SceneSpec {
  std::string name = "custom";
  double area_m2 = 3600.0;        ///< ground extent of the scene (x · y), the area to reconstruct
  double aspect = 1.0;            ///< extent in x / extent in y
  int buildings = 4;              ///< exact number of buildings, one per lot
  int empty_lots = 0;             ///< lots without a building (squares; free-standing canopies go there)
  double min_height_m = 8.0;      ///< lowest building top
  double max_height_m = 18.0;     ///< highest point of the scene: one building reaches it exactly
  double street_width_m = 8.0;    ///< minimum gap between buildings of neighbouring lots
  double min_fill = 0.55;         ///< footprint side / buildable lot side, lower bound
  double max_fill = 0.85;         ///< ... upper bound
  double lot_jitter = 0.2;        ///< relative variation of lot widths
  // Footprint shapes, relative weights (a lot too small for the drawn shape gets a rectangle).
  double weight_rectangle = 1.0, weight_l_shape = 0.0, weight_u_shape = 0.0, weight_courtyard = 0.0;
  // Roofs of rectangular buildings, relative weights (other shapes have flat roofs).
  double weight_flat = 1.0, weight_gable = 0.0, weight_hip = 0.0;
  int towers = 0;                 ///< towers on the flat roofs of rectangular buildings
  int passages = 0;               ///< buildings with a through-passage at ground level
  int bridges = 0;                ///< bridges between buildings of neighbouring lots
  int attached_canopies = 0;      ///< canopies attached to a facade, on two posts
  int freestanding_canopies = 0;  ///< canopies on four or more posts, in empty lots
  int balcony_stacks = 0;         ///< vertical stacks of balconies (fire escapes), one per floor
  double ground_thickness_m = 1.0;///< depth of the ground slab
  double tessellation_m = 0.0;    ///< 0: lean mesh; > 0: refine until no edge is longer (dense benchmarks)

  /// Throws ConfigError "scene spec '<name>': <field> ..." for the first invalid field.
  void check() const;
};

struct Building {
  FootprintShape shape = FootprintShape::Rectangle;
  RoofType roof = RoofType::Flat;
  std::vector<Vec2d> footprint;   ///< outer ring, counter-clockwise seen from above (ENU x, y)
  std::vector<Vec2d> courtyard;   ///< inner ring of a Courtyard footprint (counter-clockwise), else empty
  double eave_height_m = 0.0;     ///< top of the walls (the roof for flat roofs)
  double height_m = 0.0;          ///< highest point (ridge, or tower top)
  bool has_tower = false;
  bool has_passage = false;
  /// Area inside the outer ring minus the courtyard (a passage's floor is included).
  double footprint_area_m2() const;
};

enum class OverhangKind { FreestandingCanopy, AttachedCanopy, Balcony, Passage, Bridge };
const char* overhang_kind_name(OverhangKind kind);

/// A structure with free space beneath it (what a 2.5D height map cannot represent).
struct Overhang {
  OverhangKind kind = OverhangKind::Balcony;
  Box3d bounds;              ///< the structure's box (for a Passage: the free space of the passage)
  int building = -1;         ///< host building (-1 for a free-standing canopy)
  int other_building = -1;   ///< the second building of a Bridge
};

struct UrbanScene {
  std::string preset;                        ///< spec name, or "mesh:<path>" for a user mesh
  std::uint64_t seed = 0;
  TriangleMesh mesh;                         ///< one closed, outward-oriented 2-manifold
  /// Per triangle (empty for user meshes): what it is, and whose it is: building i → i,
  /// overhang j → buildings.size() + j, ground → -1.
  std::vector<SurfaceKind> triangle_kinds;
  std::vector<std::int32_t> triangle_parts;
  std::vector<Building> buildings;
  std::vector<Overhang> overhangs;
  Box3d extent;                              ///< ground extent (z from slab bottom to max height)
  double area_m2 = 0.0;                      ///< ground extent in x · y

  double max_height_m() const;               ///< highest building point, 0 without buildings
  std::size_t count_overhangs(OverhangKind kind) const;
};

/// Builds the scene of `spec` (checked first) for `seed`. Throws ConfigError for a bad spec and
/// Error if the spec cannot be realised (e.g. more bridges than neighbouring building pairs).
UrbanScene generate_scene(const SceneSpec& spec, std::uint64_t seed);

/// The scene's mesh without the triangles of the given kinds (e.g. GroundBase for sampling: the
/// slab's sides and bottom are never visible). Not watertight any more; vertices are compacted.
TriangleMesh mesh_without(const UrbanScene& scene, const std::vector<SurfaceKind>& kinds);
/// What planning should sample: everything but the invisible base of the ground slab.
TriangleMesh sampling_mesh(const UrbanScene& scene);

}  // namespace reconplan
