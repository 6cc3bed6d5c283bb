// Geometry of a planned scene: every part as planar faces that close up exactly with their
// neighbours (see urban_scene.h, "Watertightness").
#include <algorithm>

#include "reconplan/scene/scene_plan.h"

namespace reconplan::scene {
namespace {

/// Outward horizontal direction of footprint edge p→q of a counter-clockwise ring.
Vec3d outward_of_edge(const Vec2d& p, const Vec2d& q) {
  const Vec2d d = (q - p).normalized();
  return {d.y(), -d.x(), 0.0};
}

class SceneEmitter {
 public:
  SceneEmitter(const ScenePlan& plan, FaceMeshBuilder& out) : plan_(plan), out_(out), lot_holes_(plan.lots.size()) {}

  void emit(double ground_thickness_m) {
    for (std::size_t b = 0; b < plan_.buildings.size(); ++b) emit_building(static_cast<int>(b));
    for (std::size_t s = 0; s < plan_.structures.size(); ++s) emit_structure(plan_.structures[s], structure_part(s));
    emit_ground(ground_thickness_m);
  }

 private:
  std::int32_t structure_part(std::size_t s) const {
    return static_cast<std::int32_t>(plan_.buildings.size() + s);
  }

  void face(std::vector<Vec3d> outer, std::vector<std::vector<Vec3d>> holes, const Vec3d& outward, SurfaceKind kind,
            std::int32_t part) {
    out_.add(PlanarFace{std::move(outer), std::move(holes), outward, kind, part});
  }

  std::vector<std::vector<Vec3d>> openings(int building, int edge) const {
    auto it = plan_.openings.find({building, edge});
    return it == plan_.openings.end() ? std::vector<std::vector<Vec3d>>{} : it->second;
  }

  void emit_building(int b) {
    const BuildingPlan& plan = plan_.buildings[static_cast<std::size_t>(b)];
    const Building& info = plan.info;
    if (info.shape == FootprintShape::Rectangle) {
      std::vector<std::vector<Vec3d>> roof_holes;
      if (plan.tower) roof_holes.push_back(plan.tower->rect.ring(info.eave_height_m));
      const auto contacts = emit_box_building(plan.box, 0.0, info.eave_height_m, plan.tower ? info.eave_height_m : info.height_m,
                                              info.roof, plan.ridge_axis, plan.passage, roof_holes, b, true);
      for (const auto& c : contacts) lot_holes_[static_cast<std::size_t>(plan.lot)].push_back(c);
      if (plan.tower) {
        const TowerPlan& t = *plan.tower;
        const int ridge_axis = t.rect.width() >= t.rect.depth() ? 0 : 1;
        emit_box_building(t.rect, info.eave_height_m, t.eave, t.top, t.roof, ridge_axis, std::nullopt, {}, b, false);
      }
    } else {
      emit_prism_building(plan, b);
    }
  }

  /// A building over a rectangle from z_base: walls (with gable ends, passage entrances and
  /// openings), roof, passage walls and ceiling. Returns its contact rings at z_base (the holes
  /// that the surface below must have).
  std::vector<std::vector<Vec3d>> emit_box_building(const Rect& r, double z_base, double eave, double top, RoofType roof,
                                                    int ridge_axis, const std::optional<PassagePlan>& passage,
                                                    const std::vector<std::vector<Vec3d>>& roof_holes, int b,
                                                    bool has_openings) {
    const std::vector<Vec2d> corners = r.ring2();
    const Vec2d centre(0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1));
    for (int e = 0; e < 4; ++e) {
      const Vec2d& p = corners[static_cast<std::size_t>(e)];
      const Vec2d& q = corners[static_cast<std::size_t>((e + 1) % 4)];
      const int constant_axis = e % 2 == 0 ? 1 : 0;  // edges 0, 2 run along x at constant y
      std::vector<Vec3d> loop{{p.x(), p.y(), z_base}};
      if (passage && passage->axis == constant_axis) {
        // Entrance of the passage: a notch in the bottom of the wall, ordered from p to q.
        const int along = 1 - constant_axis;
        double a = passage->c0, c = passage->c1;
        if (q[along] < p[along]) std::swap(a, c);
        auto at = [&](double s, double z) {
          Vec3d v(p.x(), p.y(), z);
          v[along] = s;
          return v;
        };
        loop.insert(loop.end(), {at(a, z_base), at(a, passage->height), at(c, passage->height), at(c, z_base)});
      }
      loop.push_back({q.x(), q.y(), z_base});
      loop.push_back({q.x(), q.y(), eave});
      if (roof == RoofType::Gable && constant_axis == ridge_axis) {
        Vec3d ridge(p.x(), p.y(), top);
        ridge[1 - ridge_axis] = centre[1 - ridge_axis];
        loop.push_back(ridge);
      }
      loop.push_back({p.x(), p.y(), eave});
      face(loop, has_openings ? openings(b, e) : std::vector<std::vector<Vec3d>>{}, outward_of_edge(p, q),
           SurfaceKind::Wall, b);
    }
    emit_roof(r, eave, top, roof, ridge_axis, roof_holes, b);

    if (!passage) return {r.ring(z_base)};
    const PassagePlan& ps = *passage;
    const int across = 1 - ps.axis;
    auto point = [&](double s_along, double s_across, double z) {
      Vec3d v(0, 0, z);
      v[ps.axis] = s_along;
      v[across] = s_across;
      return v;
    };
    const double a0 = r.lo(ps.axis), a1 = r.hi(ps.axis);
    for (double c : {ps.c0, ps.c1}) {
      Vec3d into = Vec3d::Zero();
      into[across] = c == ps.c0 ? 1.0 : -1.0;  // the passage's walls face into the passage
      face({point(a0, c, z_base), point(a1, c, z_base), point(a1, c, ps.height), point(a0, c, ps.height)}, {}, into,
           SurfaceKind::Wall, b);
    }
    face({point(a0, ps.c0, ps.height), point(a1, ps.c0, ps.height), point(a1, ps.c1, ps.height),
          point(a0, ps.c1, ps.height)},
         {}, -Vec3d::UnitZ(), SurfaceKind::Overhang, b);
    Rect leg0 = r, leg1 = r;
    (across == 0 ? leg0.x1 : leg0.y1) = ps.c0;
    (across == 0 ? leg1.x0 : leg1.y0) = ps.c1;
    return {leg0.ring(z_base), leg1.ring(z_base)};
  }

  void emit_roof(const Rect& r, double eave, double top, RoofType roof, int ridge_axis,
                 const std::vector<std::vector<Vec3d>>& holes, int b) {
    const Vec3d up = Vec3d::UnitZ();
    if (roof == RoofType::Flat) {
      face(r.ring(eave), holes, up, SurfaceKind::Roof, b);
      return;
    }
    // In (along, across) coordinates of the ridge; `at` maps them to the world.
    const int along = ridge_axis, across = 1 - ridge_axis;
    auto at = [&](double s_along, double s_across, double z) {
      Vec3d v(0, 0, z);
      v[along] = s_along;
      v[across] = s_across;
      return v;
    };
    const double a0 = r.lo(along), a1 = r.hi(along), c0 = r.lo(across), c1 = r.hi(across);
    const double cm = 0.5 * (c0 + c1);
    const double inset = roof == RoofType::Hip ? 0.5 * (c1 - c0) : 0.0;
    const Vec3d r0 = at(a0 + inset, cm, top), r1 = at(a1 - inset, cm, top);
    face({at(a0, c0, eave), at(a1, c0, eave), r1, r0}, {}, up, SurfaceKind::Roof, b);
    face({at(a1, c1, eave), at(a0, c1, eave), r0, r1}, {}, up, SurfaceKind::Roof, b);
    if (roof == RoofType::Hip) {
      face({at(a0, c1, eave), at(a0, c0, eave), r0}, {}, up, SurfaceKind::Roof, b);
      face({at(a1, c0, eave), at(a1, c1, eave), r1}, {}, up, SurfaceKind::Roof, b);
    }
  }

  /// L, U and courtyard footprints: flat roof over walls along both rings.
  void emit_prism_building(const BuildingPlan& plan, int b) {
    const Building& info = plan.info;
    const double h = info.eave_height_m;
    auto walls = [&](const std::vector<Vec2d>& ring, bool outer) {
      for (std::size_t e = 0; e < ring.size(); ++e) {
        const Vec2d& p = ring[e];
        const Vec2d& q = ring[(e + 1) % ring.size()];
        const Vec3d out = outer ? outward_of_edge(p, q) : Vec3d(-outward_of_edge(p, q));
        face({{p.x(), p.y(), 0.0}, {q.x(), q.y(), 0.0}, {q.x(), q.y(), h}, {p.x(), p.y(), h}},
             outer ? openings(b, static_cast<int>(e)) : std::vector<std::vector<Vec3d>>{}, out, SurfaceKind::Wall, b);
      }
    };
    auto lifted = [](const std::vector<Vec2d>& ring, double z) {
      std::vector<Vec3d> out;
      for (const auto& p : ring) out.emplace_back(p.x(), p.y(), z);
      return out;
    };
    walls(info.footprint, true);
    std::vector<std::vector<Vec3d>> roof_holes;
    if (!info.courtyard.empty()) {
      walls(info.courtyard, false);
      roof_holes.push_back(lifted(info.courtyard, h));
      face(lifted(info.courtyard, 0.0), {}, Vec3d::UnitZ(), SurfaceKind::Ground, -1);
    }
    face(lifted(info.footprint, h), roof_holes, Vec3d::UnitZ(), SurfaceKind::Roof, b);
    lot_holes_[static_cast<std::size_t>(plan.lot)].push_back(lifted(info.footprint, 0.0));
  }

  void emit_structure(const StructurePlan& s, std::int32_t part) {
    const Vec3d lo = s.box.min(), hi = s.box.max();
    const Rect top_rect{lo.x(), lo.y(), hi.x(), hi.y()};
    face(top_rect.ring(hi.z()), {}, Vec3d::UnitZ(), SurfaceKind::Overhang, part);
    std::vector<std::vector<Vec3d>> post_holes;
    for (const Rect& post : s.posts) post_holes.push_back(post.ring(lo.z()));
    face(top_rect.ring(lo.z()), post_holes, -Vec3d::UnitZ(), SurfaceKind::Overhang, part);
    for (int axis = 0; axis < 2; ++axis) {
      for (int side = 0; side < 2; ++side) {
        if (std::find(s.open.begin(), s.open.end(), std::make_pair(axis, side)) != s.open.end()) continue;
        const double w = side == 0 ? lo[axis] : hi[axis];
        const int other = 1 - axis;
        auto at = [&](double t, double z) {
          Vec3d v(0, 0, z);
          v[axis] = w;
          v[other] = t;
          return v;
        };
        Vec3d out = Vec3d::Zero();
        out[axis] = side == 0 ? -1.0 : 1.0;
        face({at(lo[other], lo.z()), at(hi[other], lo.z()), at(hi[other], hi.z()), at(lo[other], hi.z())}, {}, out,
             SurfaceKind::Overhang, part);
      }
    }
    for (const Rect& post : s.posts) {
      const std::vector<Vec2d> c = post.ring2();
      for (std::size_t e = 0; e < 4; ++e) {
        const Vec2d& p = c[e];
        const Vec2d& q = c[(e + 1) % 4];
        face({{p.x(), p.y(), 0.0}, {q.x(), q.y(), 0.0}, {q.x(), q.y(), lo.z()}, {p.x(), p.y(), lo.z()}}, {},
             outward_of_edge(p, q), SurfaceKind::Overhang, part);
      }
      lot_holes_[static_cast<std::size_t>(s.lot)].push_back(post.ring(0.0));
    }
  }

  /// Lots (top, with every footprint cut out), then the slab's sides and bottom. Lots share whole
  /// edges with their neighbours; the sides carry the grid lines' vertices along their top edge.
  void emit_ground(double thickness) {
    for (std::size_t l = 0; l < plan_.lots.size(); ++l)
      face(plan_.lots[l].ring(0.0), lot_holes_[l], Vec3d::UnitZ(), SurfaceKind::Ground, -1);
    const Rect& e = plan_.extent;
    const double zb = -thickness;
    auto side = [&](int axis, double w, const std::vector<double>& lines, const Vec3d& out) {
      auto at = [&](double t, double z) {
        Vec3d v(0, 0, z);
        v[1 - axis] = w;
        v[axis] = t;
        return v;
      };
      std::vector<Vec3d> loop;
      for (double t : lines) loop.push_back(at(t, 0.0));
      loop.push_back(at(lines.back(), zb));
      loop.push_back(at(lines.front(), zb));
      face(loop, {}, out, SurfaceKind::GroundBase, -1);
    };
    side(0, e.y0, plan_.xs, -Vec3d::UnitY());
    side(0, e.y1, plan_.xs, Vec3d::UnitY());
    side(1, e.x0, plan_.ys, -Vec3d::UnitX());
    side(1, e.x1, plan_.ys, Vec3d::UnitX());
    face(e.ring(zb), {}, -Vec3d::UnitZ(), SurfaceKind::GroundBase, -1);
  }

  const ScenePlan& plan_;
  FaceMeshBuilder& out_;
  std::vector<std::vector<std::vector<Vec3d>>> lot_holes_;
};

}  // namespace

void emit_scene(const ScenePlan& plan, double ground_thickness_m, FaceMeshBuilder& out) {
  SceneEmitter(plan, out).emit(ground_thickness_m);
}

}  // namespace reconplan::scene
