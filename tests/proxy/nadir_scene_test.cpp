// The simulated nadir capture of a built-in scene: watertight proxy, overhangs filled in (the
// space under bridges and canopies becomes solid, §4.1 / §7 of the paper), and an airspace that
// keeps its distance from the proxy.
#include <gtest/gtest.h>

#include "reconplan/proxy/proxy_builder.h"
#include "reconplan/scene/scene_presets.h"
#include "test_helpers.h"

namespace reconplan::proxy {
namespace {

TEST(NadirScene, TownSmallProxyIsClosedAndHasNoOverhangs) {
  const UrbanScene scene = generate_scene(scene_preset("town-small"), 1);
  ProxyOptions options;
  options.gsd_m = 0.25;  // coarse: keeps the test fast
  const Proxy proxy = build_proxy(options, &scene.mesh);
  EXPECT_TRUE(is_watertight(proxy.mesh));
  EXPECT_LT(proxy.mesh.num_triangles(), proxy.statistics["triangles"]["unsimplified"].get<std::size_t>() / 2);
  ASSERT_FALSE(scene.overhangs.empty());
  const HeightMap& h = proxy.height_map;
  for (const Overhang& o : scene.overhangs) {
    if (o.kind == OverhangKind::Passage) continue;  // its free space is inside the bounds
    // Just below the structure there is free space in the truth, but solid in the proxy.
    const Vec3d below(o.bounds.center().x(), o.bounds.center().y(), o.bounds.min().z() - 0.3);
    if (below.z() < 0.2) continue;
    const float top = h.at(h.column_of(below.x()), h.row_of(below.y()));
    EXPECT_GE(top, below.z()) << overhang_kind_name(o.kind);
  }
  // The roofs are where they should be: the highest proxy point is the highest building point.
  EXPECT_NEAR(bounding_box(proxy.mesh).max().z(), scene.max_height_m(), 0.3);

  HeightMapAirspaceOptions air_options;
  air_options.bounds_margin_m = 0;
  const auto air = build_height_map_airspace(proxy, air_options);
  // Any safe point above a roof keeps 2.5 m from it.
  for (const Building& b : scene.buildings) {
    Vec2d c = Vec2d::Zero();
    for (const Vec2d& p : b.footprint) c += p;
    c /= static_cast<double>(b.footprint.size());
    const double roof = h.at(h.column_of(c.x()), h.row_of(c.y()));
    EXPECT_FALSE(air->is_safe(Vec3d(c.x(), c.y(), roof + 2.4)));
  }
}

}  // namespace
}  // namespace reconplan::proxy
