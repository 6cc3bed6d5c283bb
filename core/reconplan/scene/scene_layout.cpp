// Random layout of a scene: lot grid, buildings (footprint, heights, roof, passage, tower) and the
// structures attached to them (bridges, balconies, canopies). Geometry: scene_geometry.cpp.
#include <algorithm>
#include <cmath>
#include <string>

#include <spdlog/spdlog.h>

#include "reconplan/scene/polygon_triangulation.h"
#include "reconplan/scene/scene_plan.h"
#include "reconplan/util/error.h"

namespace reconplan::scene {
namespace {

constexpr double kClearance = 0.3;     // m between structures that do not belong together
constexpr double kWallMargin = 0.5;    // m from an opening to the edges of its wall
constexpr int kPlacementTries = 300;

/// Grid lines from lo to hi in n cells of jittered width, snapped to 5 cm.
std::vector<double> grid_lines(double lo, double hi, int n, double jitter, SceneRandom& random) {
  std::vector<double> widths(static_cast<std::size_t>(n));
  double total = 0.0;
  for (auto& w : widths) total += (w = 1.0 + random.uniform(-jitter, jitter));
  std::vector<double> lines{lo};
  double acc = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    acc += widths[static_cast<std::size_t>(i)];
    lines.push_back(snap(lo + (hi - lo) * acc / total));
  }
  lines.push_back(hi);
  return lines;
}

bool overlaps(const Box3d& a, const Box3d& b, double clearance) {
  for (int k = 0; k < 3; ++k)
    if (a.min()[k] >= b.max()[k] + clearance || b.min()[k] >= a.max()[k] + clearance) return false;
  return true;
}

/// Ring in a box from local coordinates (u, v) ∈ [0, A] × [0, B] with optional transposition and
/// mirroring, made counter-clockwise.
std::vector<Vec2d> place_ring(const std::vector<Vec2d>& local, const Rect& box, bool transpose, bool mirror_u,
                              bool mirror_v) {
  const double a = transpose ? box.depth() : box.width();
  const double b = transpose ? box.width() : box.depth();
  std::vector<Vec2d> ring;
  for (Vec2d p : local) {
    if (mirror_u) p.x() = a - p.x();
    if (mirror_v) p.y() = b - p.y();
    if (transpose) std::swap(p.x(), p.y());
    ring.emplace_back(snap(box.x0 + p.x()), snap(box.y0 + p.y()));
  }
  if (signed_area(ring) < 0.0) std::reverse(ring.begin(), ring.end());
  return ring;
}

struct Wall {
  int building, edge;
  Vec2d p, q;
  double top;
};

class Layout {
 public:
  Layout(const SceneSpec& spec, SceneRandom& random) : spec_(spec), random_(random) {}

  ScenePlan run() {
    make_lots();
    choose_roles();
    for (std::size_t b = 0; b < plan_.buildings.size(); ++b) make_building(static_cast<int>(b));
    for (const auto& pair : bridge_pairs_) place_bridge(pair);
    for (int i = 0; i < spec_.balcony_stacks; ++i) try_place("balcony stack", [&] { return place_balcony_stack(); });
    for (int i = 0; i < spec_.attached_canopies; ++i) try_place("attached canopy", [&] { return place_attached_canopy(); });
    for (int i = 0; i < spec_.freestanding_canopies; ++i)
      try_place("free-standing canopy", [&] { return place_freestanding_canopy(); });
    for (const auto& b : plan_.buildings) {
      if (!b.passage) continue;
      const PassagePlan& p = *b.passage;
      Box3d bounds;
      const int across = 1 - p.axis;
      Vec3d lo(0, 0, 0), hi(0, 0, p.height);
      lo[p.axis] = b.box.lo(p.axis);
      hi[p.axis] = b.box.hi(p.axis);
      lo[across] = p.c0;
      hi[across] = p.c1;
      plan_.passages.push_back({OverhangKind::Passage, Box3d(lo, hi), static_cast<int>(&b - plan_.buildings.data()), -1});
    }
    return std::move(plan_);
  }

 private:
  struct BridgePair {
    int a, b, axis;   ///< building a lies below building b along axis
    double z0, height;
  };

  void make_lots() {
    const double lx = snap(std::sqrt(spec_.area_m2 * spec_.aspect), 0.1);
    const double ly = snap(spec_.area_m2 / lx, 0.1);
    plan_.extent = {-0.5 * lx, -0.5 * ly, 0.5 * lx, 0.5 * ly};
    const int total = spec_.buildings + spec_.empty_lots;
    nx_ = std::max(1, static_cast<int>(std::lround(std::sqrt(total * lx / ly))));
    ny_ = (total + nx_ - 1) / nx_;
    plan_.xs = grid_lines(plan_.extent.x0, plan_.extent.x1, nx_, spec_.lot_jitter, random_);
    plan_.ys = grid_lines(plan_.extent.y0, plan_.extent.y1, ny_, spec_.lot_jitter, random_);
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i)
        plan_.lots.push_back({plan_.xs[static_cast<std::size_t>(i)], plan_.ys[static_cast<std::size_t>(j)],
                              plan_.xs[static_cast<std::size_t>(i) + 1], plan_.ys[static_cast<std::size_t>(j) + 1]});
    std::vector<int> cells(plan_.lots.size());
    for (std::size_t c = 0; c < cells.size(); ++c) cells[c] = static_cast<int>(c);
    random_.shuffle(cells);
    plan_.lot_building.assign(plan_.lots.size(), -1);
    plan_.buildings.resize(static_cast<std::size_t>(spec_.buildings));
    for (int b = 0; b < spec_.buildings; ++b) {
      plan_.lot_building[static_cast<std::size_t>(cells[static_cast<std::size_t>(b)])] = b;
      plan_.buildings[static_cast<std::size_t>(b)].lot = cells[static_cast<std::size_t>(b)];
    }
  }

  /// Bridge pairs, passages, towers and the tallest building, before any dimension is drawn (the
  /// roles constrain footprints and heights).
  void choose_roles() {
    std::vector<BridgePair> candidates;
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const int here = plan_.lot_building[static_cast<std::size_t>(j * nx_ + i)];
        if (here < 0) continue;
        if (i + 1 < nx_ && plan_.lot_building[static_cast<std::size_t>(j * nx_ + i + 1)] >= 0)
          candidates.push_back({here, plan_.lot_building[static_cast<std::size_t>(j * nx_ + i + 1)], 0, 0, 0});
        if (j + 1 < ny_ && plan_.lot_building[static_cast<std::size_t>((j + 1) * nx_ + i)] >= 0)
          candidates.push_back({here, plan_.lot_building[static_cast<std::size_t>((j + 1) * nx_ + i)], 1, 0, 0});
      }
    random_.shuffle(candidates);
    for (auto& c : candidates) {
      if (static_cast<int>(bridge_pairs_.size()) == spec_.bridges) break;
      auto& a = plan_.buildings[static_cast<std::size_t>(c.a)];
      auto& b = plan_.buildings[static_cast<std::size_t>(c.b)];
      if (a.bridge_host || b.bridge_host) continue;
      a.bridge_host = b.bridge_host = true;
      a.centred[1 - c.axis] = b.centred[1 - c.axis] = true;
      c.z0 = snap(random_.uniform(4.5, 6.0));
      c.height = snap(random_.uniform(3.0, 3.6));
      bridge_pairs_.push_back(c);
    }
    if (static_cast<int>(bridge_pairs_.size()) < spec_.bridges)
      throw Error("scene '" + spec_.name + "': only " + std::to_string(bridge_pairs_.size()) + " of " +
                  std::to_string(spec_.bridges) + " bridges fit (each needs two buildings in neighbouring lots)");

    std::vector<int> order(plan_.buildings.size());
    for (std::size_t b = 0; b < order.size(); ++b) order[b] = static_cast<int>(b);
    random_.shuffle(order);
    int passages = 0, towers = 0;
    for (int b : order) {
      auto& plan = plan_.buildings[static_cast<std::size_t>(b)];
      if (plan.bridge_host) continue;
      if (passages < spec_.passages) {
        passage_wanted_.push_back(b);
        ++passages;
      } else if (towers < spec_.towers) {
        tower_wanted_.push_back(b);
        ++towers;
      }
    }
    if (passages < spec_.passages || towers < spec_.towers)
      throw Error("scene '" + spec_.name + "': too few buildings for the requested bridges, passages and towers");
    tallest_ = !tower_wanted_.empty() ? tower_wanted_.front() : order.front();
  }

  bool wants(const std::vector<int>& list, int b) const { return std::find(list.begin(), list.end(), b) != list.end(); }

  double required_eave(int b) const {
    double eave = 3.0;
    for (const auto& p : bridge_pairs_)
      if (p.a == b || p.b == b) eave = std::max(eave, p.z0 + p.height + 1.5);
    if (wants(passage_wanted_, b)) eave = std::max(eave, 8.0);
    return eave;
  }

  void make_building(int b) {
    BuildingPlan& plan = plan_.buildings[static_cast<std::size_t>(b)];
    Building& info = plan.info;
    const Rect avail = plan_.lots[static_cast<std::size_t>(plan.lot)].shrunk(0.5 * spec_.street_width_m);
    double lo[2], hi[2];
    for (int axis = 0; axis < 2; ++axis) {
      const double fill_lo = plan.centred[axis] ? std::max(spec_.min_fill, 0.6) : spec_.min_fill;
      double size = std::max(4.0, snap(avail.size(axis) * random_.uniform(fill_lo, std::max(fill_lo, spec_.max_fill))));
      // Room for a passage's legs or a tower's setback.
      if (wants(passage_wanted_, b) || wants(tower_wanted_, b)) size = std::max(size, snap(std::min(avail.size(axis), 10.0)));
      const double centre = 0.5 * (avail.lo(axis) + avail.hi(axis));
      lo[axis] = plan.centred[axis] ? snap(centre - 0.5 * size) : snap(avail.lo(axis) + random_.uniform(0.0, avail.size(axis) - size));
      hi[axis] = snap(lo[axis] + size);
    }
    plan.box = {lo[0], lo[1], hi[0], hi[1]};
    const Rect& box = plan.box;
    const double min_side = std::min(box.width(), box.depth());
    const bool special = plan.bridge_host || wants(passage_wanted_, b) || wants(tower_wanted_, b);

    // Footprint.
    info.shape = FootprintShape::Rectangle;
    if (!special) {
      const std::size_t pick = random_.weighted_index(
          {spec_.weight_rectangle, spec_.weight_l_shape, spec_.weight_u_shape, spec_.weight_courtyard});
      const double needed[] = {0.0, 10.0, 14.0, 18.0};
      if (min_side >= needed[pick]) info.shape = static_cast<FootprintShape>(pick);
    }
    make_footprint(plan);

    // Roof type.
    info.roof = RoofType::Flat;
    if (info.shape == FootprintShape::Rectangle && !wants(tower_wanted_, b))
      info.roof = static_cast<RoofType>(random_.weighted_index({spec_.weight_flat, spec_.weight_gable, spec_.weight_hip}));
    const int longer = box.width() >= box.depth() ? 0 : 1;
    plan.ridge_axis = info.roof == RoofType::Gable && random_.chance(0.2) ? 1 - longer : longer;

    // Heights: the top first (one building reaches the maximum exactly), then the eaves.
    double top = b == tallest_ ? spec_.max_height_m : snap(random_.uniform(spec_.min_height_m, spec_.max_height_m));
    const double need = required_eave(b);
    if (info.roof != RoofType::Flat) {
      const double half_span = 0.5 * box.size(1 - plan.ridge_axis);
      const double rise = snap(std::tan(random_.uniform(25.0, 40.0) * M_PI / 180.0) * half_span);
      top = std::min(spec_.max_height_m, std::max(top, need + 1.0));
      info.eave_height_m = std::max({need, 3.0, snap(top - rise)});
      if (top - info.eave_height_m < 0.5) info.roof = RoofType::Flat;
    }
    if (info.roof == RoofType::Flat) {
      top = std::min(spec_.max_height_m, std::max(top, need));
      info.eave_height_m = top;
    }
    info.height_m = top;

    if (wants(passage_wanted_, b)) make_passage(plan);
    if (wants(tower_wanted_, b)) make_tower(plan);
    occupied_.push_back({Box3d(Vec3d(box.x0, box.y0, 0.0), Vec3d(box.x1, box.y1, info.height_m)), b});
  }

  void make_footprint(BuildingPlan& plan) {
    Building& info = plan.info;
    const Rect& box = plan.box;
    const bool transpose = random_.chance(0.5), mu = random_.chance(0.5), mv = random_.chance(0.5);
    const double a = transpose ? box.depth() : box.width();
    const double b = transpose ? box.width() : box.depth();
    switch (info.shape) {
      case FootprintShape::Rectangle:
        info.footprint = box.ring2();
        break;
      case FootprintShape::LShape: {
        const double cu = snap(a * random_.uniform(0.35, 0.6)), cv = snap(b * random_.uniform(0.35, 0.6));
        info.footprint = place_ring({{0, 0}, {a, 0}, {a, b - cv}, {a - cu, b - cv}, {a - cu, b}, {0, b}}, box, transpose, mu, mv);
        break;
      }
      case FootprintShape::UShape: {
        const double width = snap(a * random_.uniform(0.3, 0.45)), depth = snap(b * random_.uniform(0.4, 0.6));
        const double left = snap(random_.uniform(0.25 * a, a - width - 0.25 * a));
        info.footprint = place_ring({{0, 0}, {a, 0}, {a, b}, {left + width, b}, {left + width, b - depth}, {left, b - depth},
                                     {left, b}, {0, b}},
                                    box, transpose, mu, mv);
        break;
      }
      case FootprintShape::Courtyard: {
        info.footprint = box.ring2();
        const double wing = snap(random_.uniform(5.0, std::min(9.0, 0.5 * (std::min(a, b) - 6.0))));
        info.courtyard = box.shrunk(wing).ring2();
        break;
      }
    }
  }

  void make_passage(BuildingPlan& plan) {
    const Rect& box = plan.box;
    // Through the shorter dimension if the other one leaves room for two 3 m legs.
    int axis = box.width() <= box.depth() ? 0 : 1;
    if (box.size(1 - axis) < 10.0) axis = 1 - axis;
    const int across = 1 - axis;
    const double span = box.size(across);
    // 3-5 m wide between legs of ≥ 3 m; narrower in small buildings (legs ≥ 30 % of the span).
    const double width = snap(std::min(random_.uniform(3.0, 5.0), 0.4 * span));
    const double min_leg = std::min(3.0, 0.3 * span);
    const double c0 = snap(box.lo(across) + random_.uniform(min_leg, std::max(min_leg, span - min_leg - width)));
    const double height = snap(std::min(random_.uniform(3.5, 5.0), plan.info.eave_height_m - 2.5));
    plan.passage = PassagePlan{axis, c0, snap(c0 + width), height};
    plan.info.has_passage = true;
  }

  void make_tower(BuildingPlan& plan) {
    Building& info = plan.info;
    const Rect& box = plan.box;
    const double top = info.height_m;
    if (std::min(box.width(), box.depth()) < 6.0) {
      spdlog::warn("scene '{}': building {} is too small for a tower (kept a flat roof)", spec_.name, &plan - plan_.buildings.data());
      return;
    }
    info.eave_height_m = std::max(4.0, snap(top * random_.uniform(0.35, 0.55)));
    double lo[2], hi[2];
    for (int axis = 0; axis < 2; ++axis) {
      const double size = snap(std::clamp(box.size(axis) * random_.uniform(0.3, 0.5), 3.0, box.size(axis) - 3.0));
      lo[axis] = snap(box.lo(axis) + 1.5 + random_.uniform(0.0, box.size(axis) - 3.0 - size));
      hi[axis] = snap(lo[axis] + size);
    }
    TowerPlan tower{{lo[0], lo[1], hi[0], hi[1]}, top, top, RoofType::Flat};
    if (random_.chance(0.7)) {
      const double half = 0.5 * std::min(tower.rect.width(), tower.rect.depth());
      const double rise = snap(std::min(std::tan(60.0 * M_PI / 180.0) * half, 0.4 * (top - info.eave_height_m)));
      if (rise >= 1.0) {
        tower.roof = RoofType::Hip;
        tower.eave = top - rise;
      }
    }
    plan.tower = tower;
    info.has_tower = true;
  }

  /// Walls that structures may be attached to: outer edges on the footprint's bounding box (their
  /// outside is free of the building), not passage entrances, tall enough.
  std::vector<Wall> walls(double min_top) const {
    std::vector<Wall> out;
    for (std::size_t b = 0; b < plan_.buildings.size(); ++b) {
      const BuildingPlan& plan = plan_.buildings[b];
      const auto& ring = plan.info.footprint;
      for (std::size_t e = 0; e < ring.size(); ++e) {
        const Vec2d& p = ring[e];
        const Vec2d& q = ring[(e + 1) % ring.size()];
        const int constant = p.y() == q.y() ? 1 : 0;
        if (p[constant] != plan.box.lo(constant) && p[constant] != plan.box.hi(constant)) continue;
        if (plan.passage && plan.passage->axis == constant) continue;
        if (plan.info.eave_height_m < min_top) continue;
        out.push_back({static_cast<int>(b), static_cast<int>(e), p, q, plan.info.eave_height_m});
      }
    }
    return out;
  }

  /// Box of a structure in front of `wall` from s0 to s1 along it (metres from p), z0 to z1,
  /// reaching `depth` out; the face against the wall is open.
  StructurePlan attached(const Wall& wall, double s0, double s1, double z0, double z1, double depth) const {
    const int constant = wall.p.y() == wall.q.y() ? 1 : 0, along = 1 - constant;
    const double dir = wall.q[along] > wall.p[along] ? 1.0 : -1.0;
    const Vec3d out = Vec3d(wall.q.y() - wall.p.y(), wall.p.x() - wall.q.x(), 0.0).normalized();
    const double w = wall.p[constant];
    Vec3d lo(0, 0, z0), hi(0, 0, z1);
    lo[along] = std::min(wall.p[along] + dir * s0, wall.p[along] + dir * s1);
    hi[along] = std::max(wall.p[along] + dir * s0, wall.p[along] + dir * s1);
    lo[constant] = out[constant] > 0 ? w : snap(w - depth);
    hi[constant] = out[constant] > 0 ? snap(w + depth) : w;
    StructurePlan s;
    s.box = Box3d(lo, hi);
    s.open = {{constant, out[constant] > 0 ? 0 : 1}};
    s.lot = plan_.buildings[static_cast<std::size_t>(wall.building)].lot;
    s.overhang.building = wall.building;
    return s;
  }

  /// The ring of a structure's open face (the opening in the wall it is attached to).
  static std::vector<Vec3d> open_face(const StructurePlan& s, std::pair<int, int> open) {
    // Not a structured binding: the lambda below captures it, which clang before 16 refuses (the
    // fuzz build, scripts/fuzz.sh, uses Debian's clang 14).
    const int axis = open.first, side = open.second;
    const int other = 1 - axis;
    const Vec3d lo = s.box.min(), hi = s.box.max();
    const double w = side == 0 ? lo[axis] : hi[axis];
    auto at = [&](double t, double z) {
      Vec3d v(0, 0, z);
      v[axis] = w;
      v[other] = t;
      return v;
    };
    return {at(lo[other], lo.z()), at(hi[other], lo.z()), at(hi[other], hi.z()), at(lo[other], hi.z())};
  }

  /// The space a structure on posts takes: from the ground up.
  static Box3d down_to_ground(Box3d box) {
    box.min().z() = 0.0;
    return box;
  }

  bool fits(const Box3d& box, const std::vector<int>& hosts, int lot) const {
    if (lot >= 0) {
      const Rect inner = plan_.lots[static_cast<std::size_t>(lot)].shrunk(kClearance);
      if (!inner.contains({box.min().x(), box.min().y(), box.max().x(), box.max().y()})) return false;
    }
    for (const auto& [other, building] : occupied_) {
      const bool host = std::find(hosts.begin(), hosts.end(), building) != hosts.end();
      if (host ? other.contains(box.center()) : overlaps(box, other, kClearance)) return false;
    }
    return true;
  }

  void add_structure(StructurePlan s, const std::vector<int>& walls_of, const std::vector<int>& edges) {
    for (std::size_t k = 0; k < s.open.size(); ++k)
      plan_.openings[{walls_of[k], edges[k]}].push_back(open_face(s, s.open[k]));
    s.overhang.bounds = s.box;
    occupied_.push_back({s.posts.empty() ? s.box : down_to_ground(s.box), -1});
    plan_.structures.push_back(std::move(s));
  }

  void place_bridge(const BridgePair& pair) {
    const BuildingPlan& a = plan_.buildings[static_cast<std::size_t>(pair.a)];
    const BuildingPlan& b = plan_.buildings[static_cast<std::size_t>(pair.b)];
    const int k = pair.axis, across = 1 - k;
    const double lo = std::max(a.box.lo(across), b.box.lo(across)) + kWallMargin;
    const double hi = std::min(a.box.hi(across), b.box.hi(across)) - kWallMargin;
    const double width = snap(std::min(hi - lo, random_.uniform(3.0, 4.5)));
    if (width < 2.0) throw Error("scene '" + spec_.name + "': internal error: bridge hosts do not face each other");
    const double c0 = snap(random_.uniform(lo, hi - width));
    Vec3d vlo(0, 0, pair.z0), vhi(0, 0, snap(pair.z0 + pair.height));
    vlo[k] = a.box.hi(k);
    vhi[k] = b.box.lo(k);
    vlo[across] = c0;
    vhi[across] = snap(c0 + width);
    StructurePlan s;
    s.box = Box3d(vlo, vhi);
    s.open = {{k, 0}, {k, 1}};
    s.overhang = {OverhangKind::Bridge, s.box, pair.a, pair.b};
    // Rectangle edges: 0 south (y0), 1 east (x1), 2 north (y1), 3 west (x0).
    add_structure(std::move(s), {pair.a, pair.b}, {k == 0 ? 1 : 2, k == 0 ? 3 : 0});
  }

  template <typename F>
  void try_place(const char* what, F&& place) {
    for (int t = 0; t < kPlacementTries; ++t)
      if (place()) return;
    spdlog::warn("scene '{}': no room for another {} (placed what fits)", spec_.name, what);
  }

  bool place_balcony_stack() {
    const auto candidates = walls(7.0);
    if (candidates.empty()) return false;
    const Wall& wall = candidates[static_cast<std::size_t>(random_.uniform_int(0, static_cast<std::int64_t>(candidates.size()) - 1))];
    const double len = (wall.q - wall.p).norm();
    const double width = snap(random_.uniform(2.0, 4.0)), depth = snap(random_.uniform(1.2, 1.6));
    if (len < width + 2 * kWallMargin) return false;
    const double s0 = snap(random_.uniform(kWallMargin, len - kWallMargin - width));
    std::vector<StructurePlan> floors;
    for (double z = 3.0; z + 0.2 <= wall.top - 1.0; z += 3.0) floors.push_back(attached(wall, s0, s0 + width, z, z + 0.2, depth));
    if (floors.empty()) return false;
    Box3d all = floors.front().box;
    all.extend(floors.back().box);
    if (!fits(all, {wall.building}, floors.front().lot)) return false;
    for (auto& f : floors) {
      f.overhang.kind = OverhangKind::Balcony;
      add_structure(std::move(f), {wall.building}, {wall.edge});
    }
    return true;
  }

  /// Posts of side `size` under the outer edge of an attached canopy or along both long sides
  /// of a free-standing one, at most `spacing` apart.
  static std::vector<Rect> posts_along(double t0, double t1, int along, double c, double size, double spacing) {
    std::vector<Rect> posts;
    const int n = std::max(2, static_cast<int>(std::ceil((t1 - t0) / spacing)) + 1);
    for (int i = 0; i < n; ++i) {
      const double t = snap(t0 + (t1 - t0 - size) * i / (n - 1));
      Rect r;
      (along == 0 ? r.x0 : r.y0) = t;
      (along == 0 ? r.x1 : r.y1) = snap(t + size);
      (along == 0 ? r.y0 : r.x0) = c;
      (along == 0 ? r.y1 : r.x1) = snap(c + size);
      posts.push_back(r);
    }
    return posts;
  }

  bool place_attached_canopy() {
    const auto candidates = walls(4.5);
    if (candidates.empty()) return false;
    const Wall& wall = candidates[static_cast<std::size_t>(random_.uniform_int(0, static_cast<std::int64_t>(candidates.size()) - 1))];
    const double len = (wall.q - wall.p).norm();
    const double width = snap(random_.uniform(3.0, 8.0)), depth = snap(random_.uniform(2.0, 3.5));
    const double z0 = snap(random_.uniform(2.7, 3.3)), thickness = 0.25;
    if (len < width + 2 * kWallMargin || z0 + thickness > wall.top - kWallMargin) return false;
    const double s0 = snap(random_.uniform(kWallMargin, len - kWallMargin - width));
    StructurePlan s = attached(wall, s0, s0 + width, z0, z0 + thickness, depth);
    if (!fits(down_to_ground(s.box), {wall.building}, s.lot)) return false;
    const int constant = wall.p.y() == wall.q.y() ? 1 : 0, along = 1 - constant;
    const bool outwards_positive = s.box.min()[constant] == wall.p[constant];
    const double c = outwards_positive ? snap(s.box.max()[constant] - 0.5) : snap(s.box.min()[constant] + 0.2);
    s.posts = posts_along(s.box.min()[along] + 0.2, s.box.max()[along] - 0.2, along, c, 0.3, 6.0);
    s.overhang.kind = OverhangKind::AttachedCanopy;
    add_structure(std::move(s), {wall.building}, {wall.edge});
    return true;
  }

  bool place_freestanding_canopy() {
    std::vector<int> empty;
    for (std::size_t l = 0; l < plan_.lots.size(); ++l)
      if (plan_.lot_building[l] < 0) empty.push_back(static_cast<int>(l));
    if (empty.empty()) return false;
    const int lot = empty[static_cast<std::size_t>(random_.uniform_int(0, static_cast<std::int64_t>(empty.size()) - 1))];
    const Rect area = plan_.lots[static_cast<std::size_t>(lot)].shrunk(0.5 * spec_.street_width_m + 0.5);
    const int along = random_.chance(0.5) ? 0 : 1;
    const double length = snap(std::min(area.size(along), random_.uniform(5.0, 10.0)));
    const double width = snap(std::min(area.size(1 - along), random_.uniform(3.5, 6.0)));
    if (length < 3.0 || width < 3.0) return false;
    Vec3d lo(0, 0, snap(random_.uniform(3.0, 4.2))), hi(0, 0, 0);
    hi.z() = lo.z() + 0.3;
    lo[along] = snap(area.lo(along) + random_.uniform(0.0, area.size(along) - length));
    lo[1 - along] = snap(area.lo(1 - along) + random_.uniform(0.0, area.size(1 - along) - width));
    hi[along] = snap(lo[along] + length);
    hi[1 - along] = snap(lo[1 - along] + width);
    StructurePlan s;
    s.box = Box3d(lo, hi);
    s.lot = lot;
    if (!fits(down_to_ground(s.box), {}, lot)) return false;
    for (double c : {lo[1 - along] + 0.3, hi[1 - along] - 0.65}) {
      const auto row = posts_along(lo[along] + 0.3, hi[along] - 0.3, along, snap(c), 0.35, 6.0);
      s.posts.insert(s.posts.end(), row.begin(), row.end());
    }
    s.overhang.kind = OverhangKind::FreestandingCanopy;
    add_structure(std::move(s), {}, {});
    return true;
  }

  const SceneSpec& spec_;
  SceneRandom& random_;
  ScenePlan plan_;
  int nx_ = 1, ny_ = 1;
  std::vector<BridgePair> bridge_pairs_;
  std::vector<int> passage_wanted_, tower_wanted_;
  int tallest_ = 0;
  /// Boxes of buildings (with their index) and structures (-1). A structure may touch the box of
  /// its host building only.
  std::vector<std::pair<Box3d, int>> occupied_;
};

}  // namespace

ScenePlan plan_scene(const SceneSpec& spec, SceneRandom& random) { return Layout(spec, random).run(); }

}  // namespace reconplan::scene
