#pragma once
// Internal to the scene generator: the plan of a scene (lots, buildings, attached structures)
// between the random layout (scene_layout.cpp) and the geometry (scene_geometry.cpp).
#include <array>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "reconplan/scene/face_mesh_builder.h"
#include "reconplan/scene/scene_random.h"
#include "reconplan/scene/urban_scene.h"

namespace reconplan::scene {

/// Axis-aligned rectangle in the ground plane.
struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double depth() const { return y1 - y0; }
  double lo(int axis) const { return axis == 0 ? x0 : y0; }
  double hi(int axis) const { return axis == 0 ? x1 : y1; }
  double size(int axis) const { return hi(axis) - lo(axis); }
  Rect shrunk(double m) const { return {x0 + m, y0 + m, x1 - m, y1 - m}; }
  bool contains(const Rect& r) const { return r.x0 >= x0 && r.y0 >= y0 && r.x1 <= x1 && r.y1 <= y1; }
  /// Counter-clockwise corners at height z.
  std::vector<Vec3d> ring(double z) const { return {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}}; }
  std::vector<Vec2d> ring2() const { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }
};

struct PassagePlan {
  int axis = 0;               ///< the passage runs along x (0) or y (1), through the whole building
  double c0 = 0, c1 = 0;      ///< its extent in the other coordinate
  double height = 0;          ///< height of its ceiling
};

struct TowerPlan {
  Rect rect;
  double eave = 0, top = 0;
  RoofType roof = RoofType::Flat;
};

struct BuildingPlan {
  Building info;
  int lot = -1;
  Rect box;                   ///< bounding box of the footprint
  int ridge_axis = 0;         ///< ridge direction of a gable or hip roof
  bool centred[2] = {false, false};  ///< footprint kept centred across this axis (bridge host)
  bool bridge_host = false;
  std::optional<PassagePlan> passage;
  std::optional<TowerPlan> tower;
};

/// A box-shaped structure: a canopy, balcony or bridge. Faces listed in `open` are omitted, their
/// rectangle being an opening in the wall the structure is attached to.
struct StructurePlan {
  Box3d box;
  std::vector<std::pair<int, int>> open;  ///< (axis 0 = x / 1 = y, side 0 = min / 1 = max)
  std::vector<Rect> posts;                ///< posts from the ground to the box's underside
  int lot = -1;                           ///< lot whose ground holds the posts
  Overhang overhang;
};

struct ScenePlan {
  Rect extent;
  std::vector<double> xs, ys;             ///< lot grid lines
  std::vector<Rect> lots;                 ///< lots[j * (xs.size()-1) + i]
  std::vector<int> lot_building;          ///< building index per lot, -1 if empty
  std::vector<BuildingPlan> buildings;
  std::vector<StructurePlan> structures;
  std::vector<Overhang> passages;         ///< one Overhang per passage (after the structures)
  /// Openings in walls: (building, footprint edge) → rings.
  std::map<std::pair<int, int>, std::vector<std::vector<Vec3d>>> openings;
};

/// Random layout of a checked spec.
ScenePlan plan_scene(const SceneSpec& spec, SceneRandom& random);

/// Faces of the planned scene.
void emit_scene(const ScenePlan& plan, double ground_thickness_m, FaceMeshBuilder& out);

}  // namespace reconplan::scene
