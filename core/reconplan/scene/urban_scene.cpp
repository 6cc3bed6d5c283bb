#include "reconplan/scene/urban_scene.h"

#include <algorithm>
#include <cmath>

#include "reconplan/scene/mesh_refinement.h"
#include "reconplan/scene/polygon_triangulation.h"
#include "reconplan/scene/scene_plan.h"
#include "reconplan/util/error.h"

namespace reconplan {

const char* footprint_shape_name(FootprintShape shape) {
  switch (shape) {
    case FootprintShape::Rectangle: return "rectangle";
    case FootprintShape::LShape: return "L";
    case FootprintShape::UShape: return "U";
    case FootprintShape::Courtyard: return "courtyard";
  }
  return "unknown";
}

const char* roof_type_name(RoofType roof) {
  switch (roof) {
    case RoofType::Flat: return "flat";
    case RoofType::Gable: return "gable";
    case RoofType::Hip: return "hip";
  }
  return "unknown";
}

const char* overhang_kind_name(OverhangKind kind) {
  switch (kind) {
    case OverhangKind::FreestandingCanopy: return "free-standing canopy";
    case OverhangKind::AttachedCanopy: return "attached canopy";
    case OverhangKind::Balcony: return "balcony";
    case OverhangKind::Passage: return "passage";
    case OverhangKind::Bridge: return "bridge";
  }
  return "unknown";
}

void SceneSpec::check() const {
  auto fail = [&](const std::string& message) { throw ConfigError("scene spec '" + name + "': " + message); };
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(area_m2) || area_m2 < 100.0 || area_m2 > 1e7) fail("area_m2 must be in [100, 1e7] m², got " + std::to_string(area_m2));
  if (!finite(aspect) || aspect < 0.1 || aspect > 10.0) fail("aspect must be in [0.1, 10], got " + std::to_string(aspect));
  if (buildings < 0 || empty_lots < 0 || buildings + empty_lots < 1 || buildings + empty_lots > 10000)
    fail("buildings + empty_lots must be in [1, 10000] (both ≥ 0)");
  if (!finite(min_height_m) || !finite(max_height_m) || min_height_m < 3.0 || min_height_m > max_height_m || max_height_m > 1000.0)
    fail("heights must satisfy 3 ≤ min_height_m ≤ max_height_m ≤ 1000 m");
  if (!finite(street_width_m) || street_width_m < 2.0) fail("street_width_m must be ≥ 2 m");
  if (!finite(min_fill) || !finite(max_fill) || min_fill < 0.1 || min_fill > max_fill || max_fill > 1.0)
    fail("fills must satisfy 0.1 ≤ min_fill ≤ max_fill ≤ 1");
  if (!finite(lot_jitter) || lot_jitter < 0.0 || lot_jitter > 0.5) fail("lot_jitter must be in [0, 0.5]");
  for (double w : {weight_rectangle, weight_l_shape, weight_u_shape, weight_courtyard, weight_flat, weight_gable, weight_hip})
    if (!finite(w) || w < 0.0) fail("shape and roof weights must be ≥ 0");
  if (weight_rectangle + weight_l_shape + weight_u_shape + weight_courtyard <= 0.0) fail("the shape weights are all 0");
  if (weight_flat + weight_gable + weight_hip <= 0.0) fail("the roof weights are all 0");
  if (towers < 0 || passages < 0 || bridges < 0 || attached_canopies < 0 || freestanding_canopies < 0 || balcony_stacks < 0)
    fail("counts of towers, passages, bridges, canopies and balcony stacks must be ≥ 0");
  if (towers + passages + 2 * bridges > buildings)
    fail("towers + passages + 2 · bridges (" + std::to_string(towers + passages + 2 * bridges) +
         ") exceed the number of buildings (" + std::to_string(buildings) + ")");
  if (bridges > 0 && max_height_m < 12.0) fail("bridges need max_height_m ≥ 12 m");
  if (passages > 0 && max_height_m < 8.0) fail("passages need max_height_m ≥ 8 m");
  if (freestanding_canopies > 0 && empty_lots == 0) fail("free-standing canopies need empty_lots ≥ 1");
  const double lot_side = std::sqrt(area_m2 / (buildings + empty_lots));
  if (lot_side - street_width_m < 8.0)
    fail("lots are too small: " + std::to_string(buildings + empty_lots) + " lots in " + std::to_string(area_m2) +
         " m² leave less than 8 m between streets of " + std::to_string(street_width_m) + " m");
  if (!finite(ground_thickness_m) || ground_thickness_m < 0.1) fail("ground_thickness_m must be ≥ 0.1 m");
  if (!finite(tessellation_m) || tessellation_m < 0.0 || (tessellation_m > 0.0 && tessellation_m < 0.05))
    fail("tessellation_m must be 0 (off) or ≥ 0.05 m");
}

double Building::footprint_area_m2() const {
  return scene::signed_area(footprint) - (courtyard.empty() ? 0.0 : scene::signed_area(courtyard));
}

double UrbanScene::max_height_m() const {
  double h = 0.0;
  for (const auto& b : buildings) h = std::max(h, b.height_m);
  return h;
}

std::size_t UrbanScene::count_overhangs(OverhangKind kind) const {
  return static_cast<std::size_t>(std::count_if(overhangs.begin(), overhangs.end(), [&](const Overhang& o) { return o.kind == kind; }));
}

UrbanScene generate_scene(const SceneSpec& spec, std::uint64_t seed) {
  spec.check();
  scene::SceneRandom random(seed);
  const scene::ScenePlan plan = scene::plan_scene(spec, random);
  scene::FaceMeshBuilder builder;
  scene::emit_scene(plan, spec.ground_thickness_m, builder);

  UrbanScene out;
  out.preset = spec.name;
  out.seed = seed;
  out.mesh = std::move(builder.mesh());
  out.triangle_kinds = std::move(builder.kinds());
  out.triangle_parts = std::move(builder.parts());
  for (const auto& b : plan.buildings) out.buildings.push_back(b.info);
  for (const auto& s : plan.structures) out.overhangs.push_back(s.overhang);
  out.overhangs.insert(out.overhangs.end(), plan.passages.begin(), plan.passages.end());
  if (spec.tessellation_m > 0.0)
    scene::refine_to_edge_length(out.mesh, spec.tessellation_m, out.triangle_kinds, out.triangle_parts);
  const scene::Rect& e = plan.extent;
  out.extent = Box3d(Vec3d(e.x0, e.y0, -spec.ground_thickness_m), Vec3d(e.x1, e.y1, out.max_height_m()));
  out.area_m2 = e.width() * e.depth();
  return out;
}

TriangleMesh mesh_without(const UrbanScene& scene, const std::vector<SurfaceKind>& kinds) {
  if (scene.triangle_kinds.size() != scene.mesh.num_triangles())
    return scene.mesh;  // a user mesh has no labels: nothing to drop
  TriangleMesh out;
  std::vector<int> remap(scene.mesh.num_vertices(), -1);
  for (std::size_t t = 0; t < scene.mesh.num_triangles(); ++t) {
    if (std::find(kinds.begin(), kinds.end(), scene.triangle_kinds[t]) != kinds.end()) continue;
    Vec3i tri;
    for (int k = 0; k < 3; ++k) {
      int& v = remap[static_cast<std::size_t>(scene.mesh.triangles[t][k])];
      if (v < 0) {
        v = static_cast<int>(out.vertices.size());
        out.vertices.push_back(scene.mesh.vertices[static_cast<std::size_t>(scene.mesh.triangles[t][k])]);
      }
      tri[k] = v;
    }
    out.triangles.push_back(tri);
  }
  return out;
}

TriangleMesh sampling_mesh(const UrbanScene& scene) { return mesh_without(scene, {SurfaceKind::GroundBase}); }

}  // namespace reconplan
