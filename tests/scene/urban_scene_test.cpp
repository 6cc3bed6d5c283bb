#include "reconplan/scene/urban_scene.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "reconplan/geometry/triangle_bvh.h"
#include "reconplan/scene/scene_presets.h"
#include "reconplan/util/error.h"
#include "scene_test_util.h"

namespace reconplan {
namespace {

/// The lean presets (goth1-dense is goth1-like refined: too big for a unit test).
std::vector<std::string> lean_presets() {
  std::vector<std::string> names;
  for (const auto& n : scene_preset_names())
    if (scene_preset(n).tessellation_m == 0.0) names.push_back(n);
  return names;
}

double kind_area(const UrbanScene& s, SurfaceKind kind) {
  double a = 0.0;
  for (std::size_t t = 0; t < s.mesh.num_triangles(); ++t)
    if (s.triangle_kinds[t] == kind) a += triangle_area(s.mesh, t);
  return a;
}

TEST(UrbanScene, EveryPresetIsOneWatertightOutwardSolid) {
  for (const auto& name : lean_presets()) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      SCOPED_TRACE(name + " seed " + std::to_string(seed));
      const UrbanScene s = generate_scene(scene_preset(name), seed);
      EXPECT_NO_THROW(validate_mesh(s.mesh, name));
      EXPECT_EQ(count_bad_edges(s.mesh), 0u);
      EXPECT_TRUE(is_watertight(s.mesh));
      ASSERT_EQ(s.triangle_kinds.size(), s.mesh.num_triangles());
      ASSERT_EQ(s.triangle_parts.size(), s.mesh.num_triangles());
      const std::vector<double> volumes = test::component_volumes(s.mesh);
      EXPECT_EQ(volumes.size(), 1u);  // every part is joined to the ground: one solid
      for (double v : volumes) EXPECT_GT(v, 0.0);
      // The ground has every footprint cut out (nothing of it hides under a building) but runs
      // on through the passages.
      double footprints = 0.0;
      for (const auto& b : s.buildings) footprints += b.footprint_area_m2();
      for (const auto& o : s.overhangs)
        if (o.kind == OverhangKind::Passage) footprints -= o.bounds.sizes().x() * o.bounds.sizes().y();
      EXPECT_NEAR(kind_area(s, SurfaceKind::Ground) + footprints, s.area_m2, 0.005 * s.area_m2);
    }
  }
}

TEST(UrbanScene, PresetsMatchTheirSpec) {
  for (const auto& name : lean_presets()) {
    SCOPED_TRACE(name);
    const SceneSpec spec = scene_preset(name);
    const UrbanScene s = generate_scene(spec, 7);
    EXPECT_EQ(s.preset, name);
    EXPECT_EQ(static_cast<int>(s.buildings.size()), spec.buildings);
    EXPECT_NEAR(s.max_height_m(), spec.max_height_m, 0.05);
    EXPECT_NEAR(bounding_box(s.mesh).max().z(), spec.max_height_m, 0.05);
    EXPECT_NEAR(s.area_m2, spec.area_m2, 0.01 * spec.area_m2);
    const Box3f box = bounding_box(s.mesh);
    EXPECT_NEAR(box.sizes().x() * box.sizes().y(), spec.area_m2, 0.01 * spec.area_m2);
    for (const auto& b : s.buildings) {
      EXPECT_GE(b.height_m, spec.min_height_m - 0.05);
      EXPECT_LE(b.height_m, spec.max_height_m + 1e-9);
      EXPECT_LE(b.eave_height_m, b.height_m + 1e-9);
    }
    EXPECT_EQ(static_cast<int>(s.count_overhangs(OverhangKind::Bridge)), spec.bridges);
    EXPECT_EQ(static_cast<int>(s.count_overhangs(OverhangKind::Passage)), spec.passages);
    EXPECT_EQ(static_cast<int>(s.count_overhangs(OverhangKind::AttachedCanopy)), spec.attached_canopies);
    EXPECT_EQ(static_cast<int>(s.count_overhangs(OverhangKind::FreestandingCanopy)), spec.freestanding_canopies);
    EXPECT_GE(static_cast<int>(s.count_overhangs(OverhangKind::Balcony)), spec.balcony_stacks);
  }
}

TEST(UrbanScene, DefaultPresetIsSmall) {
  EXPECT_EQ(scene_preset_names().front(), "town-small");
  const UrbanScene s = generate_scene(scene_preset("town-small"), 1);
  const double area = surface_area(s.mesh);
  EXPECT_GT(area, 8000.0);
  EXPECT_LT(area, 16000.0);
  EXPECT_LT(s.mesh.num_triangles(), 5000u);
}

TEST(UrbanScene, DeterministicBySeed) {
  const SceneSpec spec = scene_preset("goth1-like");
  const UrbanScene a = generate_scene(spec, 42), b = generate_scene(spec, 42), c = generate_scene(spec, 43);
  ASSERT_EQ(a.mesh.num_vertices(), b.mesh.num_vertices());
  ASSERT_EQ(a.mesh.num_triangles(), b.mesh.num_triangles());
  EXPECT_TRUE(a.mesh.vertices == b.mesh.vertices);
  EXPECT_TRUE(a.mesh.triangles == b.mesh.triangles);
  EXPECT_TRUE(a.triangle_kinds == b.triangle_kinds);
  EXPECT_FALSE(a.mesh.vertices == c.mesh.vertices);
}

TEST(UrbanScene, OverhangsHaveFreeSpaceBelow) {
  // What a 2.5D height map cannot hold: below each structure's underside there is air, and
  // the surface below it lies lower (ground, or the next balcony of a stack).
  for (const std::string name : {"town-small", "ca1-like", "goth1-like"}) {
    SCOPED_TRACE(name);
    const UrbanScene s = generate_scene(scene_preset(name), 3);
    const TriangleBvh bvh(s.mesh);
    ASSERT_FALSE(s.overhangs.empty());
    for (const auto& o : s.overhangs) {
      SCOPED_TRACE(overhang_kind_name(o.kind));
      const Vec3d c = o.bounds.center();
      if (o.kind == OverhangKind::Passage) {
        // Straight through at half height along its axis (the other way its walls block), and a
        // ceiling above its floor.
        const double z = 0.5 * o.bounds.max().z();
        const bool open_x = !bvh.intersect(Vec3d(o.bounds.min().x() - 1.0, c.y(), z), Vec3d::UnitX(), 0.0,
                                           o.bounds.sizes().x() + 2.0);
        const bool open_y = !bvh.intersect(Vec3d(c.x(), o.bounds.min().y() - 1.0, z), Vec3d::UnitY(), 0.0,
                                           o.bounds.sizes().y() + 2.0);
        EXPECT_NE(open_x, open_y);
        const auto up = bvh.intersect(Vec3d(c.x(), c.y(), 0.05), Vec3d::UnitZ());
        ASSERT_TRUE(up.has_value());
        EXPECT_NEAR(0.05 + up->t, o.bounds.max().z(), 1e-3);
        continue;
      }
      const Vec3d probe(c.x(), c.y(), o.bounds.min().z() - 0.3);
      const auto up = bvh.intersect(probe, Vec3d::UnitZ());
      ASSERT_TRUE(up.has_value());
      EXPECT_NEAR(up->t, 0.3, 1e-3);
      const auto down = bvh.intersect(probe, -Vec3d::UnitZ());
      ASSERT_TRUE(down.has_value());
      EXPECT_GT(down->t, 0.25);
      // From above, the structure (or something over it) is hit before the ground.
      const auto from_above = bvh.intersect(Vec3d(c.x(), c.y(), s.extent.max().z() + 5.0), -Vec3d::UnitZ());
      ASSERT_TRUE(from_above.has_value());
      EXPECT_GE(s.extent.max().z() + 5.0 - from_above->t, o.bounds.max().z() - 1e-3);
    }
  }
}

TEST(UrbanScene, SurfacesFaceOutwards) {
  // Rays from outside hit front faces first: down from above, and inwards from the sides.
  const UrbanScene s = generate_scene(scene_preset("ny1-like"), 5);
  const TriangleBvh bvh(s.mesh);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);  // test-only randomness: platform drift is harmless here
  const Box3d& e = s.extent;
  for (int i = 0; i < 300; ++i) {
    const Vec3d origin(e.min().x() + u(rng) * e.sizes().x(), e.min().y() + u(rng) * e.sizes().y(), e.max().z() + 5.0);
    const auto hit = bvh.intersect(origin, -Vec3d::UnitZ());
    ASSERT_TRUE(hit.has_value());
    EXPECT_GT(triangle_normal(s.mesh, hit->triangle).z(), 0.0f);
  }
  for (int i = 0; i < 300; ++i) {
    const Vec3d origin(e.min().x() - 5.0, e.min().y() + u(rng) * e.sizes().y(), u(rng) * e.max().z());
    const auto hit = bvh.intersect(origin, Vec3d::UnitX());
    if (hit) {
      EXPECT_LT(triangle_normal(s.mesh, hit->triangle).x(), 0.0f);
    }
  }
}

TEST(UrbanScene, VolumeOfSimpleScenesIsExact) {
  // Two flat boxes joined by a bridge, one of them with a passage: the signed volume of the
  // mesh is the slab plus the buildings plus the bridge minus the passage.
  SceneSpec spec;
  spec.name = "test-bridge";
  spec.area_m2 = 2000.0;
  spec.aspect = 2.0;
  spec.buildings = 3;
  spec.min_height_m = 14.0;
  spec.max_height_m = 20.0;
  spec.bridges = 1;
  spec.passages = 1;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const UrbanScene s = generate_scene(spec, seed);
    ASSERT_EQ(count_bad_edges(s.mesh), 0u);
    double expected = s.area_m2 * spec.ground_thickness_m;
    for (const auto& b : s.buildings) expected += b.footprint_area_m2() * b.height_m;
    for (const auto& o : s.overhangs)
      expected += (o.kind == OverhangKind::Passage ? -1.0 : 1.0) * o.bounds.volume();
    double volume = 0.0;
    for (double v : test::component_volumes(s.mesh)) volume += v;
    EXPECT_NEAR(volume, expected, 1e-4 * expected);
  }
}

TEST(UrbanScene, SamplingMeshDropsTheSlabBase) {
  const UrbanScene s = generate_scene(scene_preset("town-small"), 1);
  const TriangleMesh visible = sampling_mesh(s);
  const double base = kind_area(s, SurfaceKind::GroundBase);
  const Box3d& e = s.extent;
  EXPECT_NEAR(base, s.area_m2 + 2.0 * (e.sizes().x() + e.sizes().y()) * 1.0, 1e-2);
  EXPECT_NEAR(surface_area(visible), surface_area(s.mesh) - base, 1e-2);
  EXPECT_NO_THROW(validate_mesh(visible, "sampling mesh"));
}

TEST(UrbanScene, DenseVariantIsRefinedAndWatertight) {
  SceneSpec spec = scene_preset("town-small");
  spec.tessellation_m = 2.0;
  const UrbanScene lean = generate_scene(scene_preset("town-small"), 1);
  const UrbanScene dense = generate_scene(spec, 1);
  EXPECT_GT(dense.mesh.num_triangles(), 5 * lean.mesh.num_triangles());
  EXPECT_EQ(count_bad_edges(dense.mesh), 0u);
  EXPECT_NEAR(surface_area(dense.mesh), surface_area(lean.mesh), 1e-3 * surface_area(lean.mesh));
  EXPECT_EQ(dense.triangle_kinds.size(), dense.mesh.num_triangles());
  EXPECT_GT(scene_preset("goth1-dense").tessellation_m, 0.0);
}

TEST(UrbanScene, BadSpecsAndNamesAreClearErrors) {
  try {
    scene_preset("town-smal");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'town-small'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("oldcity-like"), std::string::npos) << e.what();
  }
  SceneSpec spec = scene_preset("town-small");
  spec.max_height_m = 2.0;
  EXPECT_THROW(generate_scene(spec, 1), ConfigError);
  spec = scene_preset("town-small");
  spec.buildings = 400;
  try {
    generate_scene(spec, 1);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lots are too small"), std::string::npos) << e.what();
  }
  spec = scene_preset("town-small");
  spec.bridges = 3;
  EXPECT_THROW(generate_scene(spec, 1), ConfigError);
}

}  // namespace
}  // namespace reconplan
