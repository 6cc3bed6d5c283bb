#include "reconplan/proxy/height_map_mesher.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "reconplan/util/error.h"

namespace reconplan::proxy {
namespace {

// The four cells around a grid corner, counter-clockwise seen from above, as offsets from the
// corner's indices: lower-left, lower-right, upper-right, upper-left.
constexpr int kLL = 0, kLR = 1, kUR = 2, kUL = 3;
/// Corner heights within this (metres) count as one plane when merging cells.
constexpr float kPlanarTolerance = 1e-4f;
constexpr std::array<int, 4> kSlotDi = {-1, 0, 0, -1};
constexpr std::array<int, 4> kSlotDj = {-1, -1, 0, 0};

/// The vertices on one corner's vertical line: each slot's group and the groups' heights.
struct Corner {
  std::array<float, 4> z{};
  std::array<std::int8_t, 4> group{};
  std::int8_t count = 0;
};

class Mesher {
 public:
  Mesher(const HeightMap& map, const HeightMapMeshOptions& options)
      : map_(map), h_(map.z), tau_(static_cast<float>(options.discontinuity_m)), options_(options) {
    const auto [lo, hi] = map.height_range();
    bottom_ = static_cast<float>(lo - std::max(1.0, map.cell_size));
    corners_w_ = map.width + 1;
    corners_h_ = map.height + 1;
  }

  MeshedHeightMap run() {
    MeshedHeightMap out;
    out.saddles_raised = remove_saddles();
    corners_.resize(static_cast<std::size_t>(corners_w_) * corners_h_);
    for (int cj = 0; cj < corners_h_; ++cj)
      for (int ci = 0; ci < corners_w_; ++ci) corners_[corner_index(ci, cj)] = group_corner(ci, cj);
    vertex_ids_.assign(corners_.size() * 4, -1);

    const std::size_t wall_triangles = emit_walls();
    const std::size_t bottom_triangles = emit_bottom();
    emit_tops();
    out.triangles_unsimplified = 2 * map_.num_cells() + wall_triangles + bottom_triangles;

    out.surface_max = HeightMap(map_.width, map_.height, map_.cell_size, map_.origin);
    for (int j = 0; j < map_.height; ++j)
      for (int i = 0; i < map_.width; ++i) {
        float m = -std::numeric_limits<float>::infinity();
        for (const auto& [ci, cj, slot] : cell_corners(i, j)) m = std::max(m, corner(ci, cj).z[corner(ci, cj).group[slot]]);
        out.surface_max.at(i, j) = m;
      }
    out.mesh = std::move(mesh_);
    out.bottom_z = bottom_;
    return out;
  }

 private:
  struct CellCorner {
    int ci, cj, slot;
  };
  /// Corners of cell (i, j) counter-clockwise from above, with the cell's slot at each.
  static std::array<CellCorner, 4> cell_corners(int i, int j) {
    return {CellCorner{i, j, kUR}, CellCorner{i + 1, j, kUL}, CellCorner{i + 1, j + 1, kLL},
            CellCorner{i, j + 1, kLR}};
  }

  bool real(int i, int j) const { return map_.inside(i, j); }
  float height(int i, int j) const { return real(i, j) ? h_[map_.index(i, j)] : bottom_; }
  std::size_t corner_index(int ci, int cj) const {
    return static_cast<std::size_t>(cj) * static_cast<std::size_t>(corners_w_) + static_cast<std::size_t>(ci);
  }
  const Corner& corner(int ci, int cj) const { return corners_[corner_index(ci, cj)]; }

  /// Whether the surface continues between two edge-adjacent cells (padding joins only padding).
  bool continuous(int ia, int ja, int ib, int jb) const {
    const bool ra = real(ia, ja), rb = real(ib, jb);
    if (ra != rb) return false;
    if (!ra) return true;
    return std::abs(height(ia, ja) - height(ib, jb)) <= tau_;
  }

  /// Groups of continuity around a corner (before equal heights are merged).
  std::array<int, 4> continuity_labels(int ci, int cj) const {
    std::array<int, 4> label = {0, 1, 2, 3};
    for (int pass = 0; pass < 4; ++pass)
      for (int s = 0; s < 4; ++s) {
        const int t = (s + 1) % 4;
        if (continuous(ci + kSlotDi[s], cj + kSlotDj[s], ci + kSlotDi[t], cj + kSlotDj[t])) {
          const int m = std::min(label[s], label[t]);
          label[s] = label[t] = m;
        }
      }
    return label;
  }

  /// A saddle: four separate real cells, one diagonal pair entirely above the other. Returns the
  /// slot to raise (the higher of the low pair) or -1.
  int saddle_slot(int ci, int cj) const {
    const auto label = continuity_labels(ci, cj);
    if (label != std::array<int, 4>{0, 1, 2, 3}) return -1;
    std::array<float, 4> z{};
    for (int s = 0; s < 4; ++s) {
      if (!real(ci + kSlotDi[s], cj + kSlotDj[s])) return -1;
      z[s] = height(ci + kSlotDi[s], cj + kSlotDj[s]);
    }
    if (std::min(z[0], z[2]) > std::max(z[1], z[3])) return z[1] >= z[3] ? 1 : 3;
    if (std::min(z[1], z[3]) > std::max(z[0], z[2])) return z[0] >= z[2] ? 0 : 2;
    return -1;
  }

  std::size_t remove_saddles() {
    std::deque<std::pair<int, int>> work;
    std::vector<char> queued(static_cast<std::size_t>(corners_w_) * corners_h_, 0);
    for (int cj = 1; cj < corners_h_ - 1; ++cj)
      for (int ci = 1; ci < corners_w_ - 1; ++ci) {
        work.emplace_back(ci, cj);
        queued[corner_index(ci, cj)] = 1;
      }
    std::size_t raised = 0;
    while (!work.empty()) {
      const auto [ci, cj] = work.front();
      work.pop_front();
      queued[corner_index(ci, cj)] = 0;
      const int slot = saddle_slot(ci, cj);
      if (slot < 0) continue;
      const int i = ci + kSlotDi[slot], j = cj + kSlotDj[slot];
      const int high_a = (slot + 1) % 4, high_b = (slot + 3) % 4;
      h_[map_.index(i, j)] = std::min(height(ci + kSlotDi[high_a], cj + kSlotDj[high_a]),
                                      height(ci + kSlotDi[high_b], cj + kSlotDj[high_b]));
      ++raised;
      // The raised cell changes the grouping at its four corners.
      for (const auto& c : cell_corners(i, j))
        if (c.ci > 0 && c.cj > 0 && c.ci < corners_w_ - 1 && c.cj < corners_h_ - 1 &&
            !queued[corner_index(c.ci, c.cj)]) {
          queued[corner_index(c.ci, c.cj)] = 1;
          work.emplace_back(c.ci, c.cj);
        }
    }
    return raised;
  }

  Corner group_corner(int ci, int cj) const {
    std::array<int, 4> label = continuity_labels(ci, cj);
    std::array<float, 4> group_z;
    group_z.fill(-std::numeric_limits<float>::infinity());
    for (int s = 0; s < 4; ++s) group_z[label[s]] = std::max(group_z[label[s]], height(ci + kSlotDi[s], cj + kSlotDj[s]));
    // Groups at the same height would be two vertices at one point: make them one.
    for (int s = 0; s < 4; ++s)
      for (int r = 0; r < 4; ++r)
        if (label[r] < label[s] && group_z[label[r]] == group_z[label[s]]) {
          const int from = label[s];
          for (int& l : label)
            if (l == from) l = label[r];
        }
    Corner c;
    std::array<int, 4> compact;
    compact.fill(-1);
    for (int s = 0; s < 4; ++s) {
      if (compact[label[s]] < 0) {
        compact[label[s]] = c.count;
        c.z[c.count] = group_z[label[s]];
        ++c.count;
      }
      c.group[s] = static_cast<std::int8_t>(compact[label[s]]);
    }
    return c;
  }

  int vertex(int ci, int cj, int group) {
    int& id = vertex_ids_[corner_index(ci, cj) * 4 + group];
    if (id < 0) {
      id = static_cast<int>(mesh_.vertices.size());
      mesh_.vertices.emplace_back(static_cast<float>(map_.origin.x() + ci * map_.cell_size),
                                  static_cast<float>(map_.origin.y() + cj * map_.cell_size),
                                  corner(ci, cj).z[group]);
    }
    return id;
  }
  int slot_vertex(int ci, int cj, int slot) { return vertex(ci, cj, corner(ci, cj).group[slot]); }

  void triangle(int a, int b, int c) { mesh_.triangles.emplace_back(a, b, c); }

  /// Groups on a corner's line from group `from` to group `to`, including both, in height order.
  std::vector<int> chain(int ci, int cj, int from, int to) const {
    const Corner& c = corner(ci, cj);
    const float z0 = c.z[from], z1 = c.z[to];
    std::vector<int> groups = {from};
    std::vector<int> between;
    for (int g = 0; g < c.count; ++g)
      if (c.z[g] > std::min(z0, z1) && c.z[g] < std::max(z0, z1)) between.push_back(g);
    std::sort(between.begin(), between.end(), [&](int a, int b) { return z0 < z1 ? c.z[a] < c.z[b] : c.z[a] > c.z[b]; });
    groups.insert(groups.end(), between.begin(), between.end());
    groups.push_back(to);
    return groups;
  }

  /// The wall on grid edge P→Q between cell a (left of P→Q seen from above) and cell b (right),
  /// given by their slots at P and Q. Returns the number of triangles.
  std::size_t wall(int pi, int pj, int qi, int qj, int a_at_p, int a_at_q, int b_at_p, int b_at_q) {
    const Corner& cp = corner(pi, pj);
    const Corner& cq = corner(qi, qj);
    const int ga_p = cp.group[a_at_p], gb_p = cp.group[b_at_p];
    const int ga_q = cq.group[a_at_q], gb_q = cq.group[b_at_q];
    if (ga_p == gb_p && ga_q == gb_q) return 0;
    // The wall's boundary: a_Q → a_P, down/up the line at P to b_P, b_P → b_Q, back along Q.
    // It is triangulated as a ladder between the two lines, walked from the a side to the b side.
    std::vector<int> left, right;
    if (ga_p == gb_p) left = {ga_p};
    else left = chain(pi, pj, ga_p, gb_p);
    if (ga_q == gb_q) right = {ga_q};
    else right = chain(qi, qj, ga_q, gb_q);
    auto progress = [](const Corner& c, const std::vector<int>& groups, std::size_t k) {
      const double span = std::abs(double(c.z[groups.back()]) - c.z[groups.front()]);
      return span > 0 ? std::abs(double(c.z[groups[k]]) - c.z[groups.front()]) / span : 1.0;
    };
    std::size_t p = 0, q = 0, count = 0;
    while (p + 1 < left.size() || q + 1 < right.size()) {
      const bool advance_left =
          q + 1 == right.size() || (p + 1 < left.size() && progress(cp, left, p + 1) <= progress(cq, right, q + 1));
      if (advance_left) {
        triangle(vertex(pi, pj, left[p]), vertex(pi, pj, left[p + 1]), vertex(qi, qj, right[q]));
        ++p;
      } else {
        triangle(vertex(pi, pj, left[p]), vertex(qi, qj, right[q + 1]), vertex(qi, qj, right[q]));
        ++q;
      }
      ++count;
    }
    return count;
  }

  std::size_t emit_walls() {
    std::size_t count = 0;
    // Edges along y (x = const) from corner (i, j) to (i, j+1): a = west cell, b = east cell.
    for (int j = 0; j < map_.height; ++j)
      for (int i = 0; i <= map_.width; ++i) count += wall(i, j, i, j + 1, kUL, kLL, kUR, kLR);
    // Edges along x (y = const) from corner (i, j) to (i+1, j): a = north cell, b = south cell.
    for (int j = 0; j <= map_.height; ++j)
      for (int i = 0; i < map_.width; ++i) count += wall(i, j, i + 1, j, kUR, kUL, kLR, kLL);
    return count;
  }

  /// The bottom face at bottom_ through every border corner, facing down, as a fan.
  std::size_t emit_bottom() {
    std::vector<std::pair<int, int>> ring;  // counter-clockwise from above
    for (int i = 0; i < map_.width; ++i) ring.emplace_back(i, 0);
    for (int j = 0; j < map_.height; ++j) ring.emplace_back(map_.width, j);
    for (int i = map_.width; i > 0; --i) ring.emplace_back(i, map_.height);
    for (int j = map_.height; j > 0; --j) ring.emplace_back(0, j);
    std::vector<int> ids;
    for (const auto& [ci, cj] : ring) {
      int slot = 0;
      while (real(ci + kSlotDi[slot], cj + kSlotDj[slot])) ++slot;  // a padding cell at this corner
      ids.push_back(slot_vertex(ci, cj, slot));
    }
    const Vec2d center = map_.origin + 0.5 * map_.cell_size * Vec2d(map_.width, map_.height);
    const int c = static_cast<int>(mesh_.vertices.size());
    mesh_.vertices.emplace_back(static_cast<float>(center.x()), static_cast<float>(center.y()), bottom_);
    for (std::size_t k = 0; k < ids.size(); ++k) triangle(c, ids[(k + 1) % ids.size()], ids[k]);  // clockwise
    return ids.size();
  }

  float corner_z(const CellCorner& c) const { return corner(c.ci, c.cj).z[corner(c.ci, c.cj).group[c.slot]]; }

  /// The slope (height change per cell along x and y) of a planar cell top; nullopt if the four
  /// corners are not coplanar.
  std::optional<std::pair<float, float>> slope(int i, int j) const {
    const auto cc = cell_corners(i, j);
    const float z00 = corner_z(cc[0]), z10 = corner_z(cc[1]), z11 = corner_z(cc[2]), z01 = corner_z(cc[3]);
    if (std::abs(z00 + z11 - z10 - z01) > kPlanarTolerance) return std::nullopt;
    return std::make_pair(0.5f * (z10 - z00 + z11 - z01), 0.5f * (z01 - z00 + z11 - z10));
  }

  /// Cells a (i, j) and b share the vertices of their common edge (b east of or north of a).
  bool joined_east(int i, int j) const {
    const Corner& lower = corner(i + 1, j);
    const Corner& upper = corner(i + 1, j + 1);
    return lower.group[kUL] == lower.group[kUR] && upper.group[kLL] == upper.group[kLR];
  }
  bool joined_north(int i, int j) const {
    const Corner& left = corner(i, j + 1);
    const Corner& right = corner(i + 1, j + 1);
    return left.group[kLR] == left.group[kUR] && right.group[kLL] == right.group[kUL];
  }

  void emit_cell(int i, int j) {
    const auto cc = cell_corners(i, j);
    std::array<int, 4> v{};
    for (int k = 0; k < 4; ++k) v[k] = slot_vertex(cc[k].ci, cc[k].cj, cc[k].slot);
    const auto z = [&](int k) { return mesh_.vertices[v[k]].z(); };
    if (std::abs(z(0) - z(2)) <= std::abs(z(1) - z(3))) {
      triangle(v[0], v[1], v[2]);
      triangle(v[0], v[2], v[3]);
    } else {
      triangle(v[0], v[1], v[3]);
      triangle(v[1], v[2], v[3]);
    }
  }

  /// A flat rectangle of cells [i0, i1) × [j0, j1): a fan through every corner on its boundary.
  void emit_rectangle(int i0, int j0, int i1, int j1) {
    std::vector<int> ring;
    auto add = [&](int ci, int cj) {
      // Any rectangle cell touching the corner has the same vertex there.
      const int i = std::clamp(ci, i0, i1 - 1), j = std::clamp(cj, j0, j1 - 1);
      const int slot = (i == ci) ? (j == cj ? kUR : kLR) : (j == cj ? kUL : kLL);
      ring.push_back(slot_vertex(ci, cj, slot));
    };
    for (int i = i0; i < i1; ++i) add(i, j0);
    for (int j = j0; j < j1; ++j) add(i1, j);
    for (int i = i1; i > i0; --i) add(i, j1);
    for (int j = j1; j > j0; --j) add(i0, j);
    // The centre of a planar rectangle lies at the mean of its corners.
    const float zc = 0.25f * (corner_z({i0, j0, kUR}) + corner_z({i1, j0, kUL}) + corner_z({i1, j1, kLL}) +
                              corner_z({i0, j1, kLR}));
    const int c = static_cast<int>(mesh_.vertices.size());
    mesh_.vertices.emplace_back(static_cast<float>(map_.origin.x() + 0.5 * (i0 + i1) * map_.cell_size),
                                static_cast<float>(map_.origin.y() + 0.5 * (j0 + j1) * map_.cell_size), zc);
    for (std::size_t k = 0; k < ring.size(); ++k) triangle(c, ring[k], ring[(k + 1) % ring.size()]);
  }

  void emit_tops() {
    if (!options_.simplify) {
      for (int j = 0; j < map_.height; ++j)
        for (int i = 0; i < map_.width; ++i) emit_cell(i, j);
      return;
    }
    std::vector<char> done(map_.num_cells(), 0);
    auto same_plane = [&](int i, int j, const std::pair<float, float>& g) {
      if (done[map_.index(i, j)]) return false;
      const auto s_ij = slope(i, j);
      return s_ij && std::abs(s_ij->first - g.first) <= kPlanarTolerance &&
             std::abs(s_ij->second - g.second) <= kPlanarTolerance;
    };
    for (int j0 = 0; j0 < map_.height; ++j0)
      for (int i0 = 0; i0 < map_.width; ++i0) {
        if (done[map_.index(i0, j0)]) continue;
        int i1 = i0 + 1, j1 = j0 + 1;
        if (const auto g = slope(i0, j0)) {
          // Grow along x while the next cell continues the plane and shares the edge's vertices,
          // then row by row while a whole row does.
          while (i1 < map_.width && same_plane(i1, j0, *g) && joined_east(i1 - 1, j0)) ++i1;
          for (bool grow = true; grow && j1 < map_.height;) {
            for (int i = i0; i < i1 && grow; ++i)
              grow = same_plane(i, j1, *g) && joined_north(i, j1 - 1) && (i == i0 || joined_east(i - 1, j1));
            if (grow) ++j1;
          }
        }
        const long w = i1 - i0, h = j1 - j0;
        if (w >= 2 && h >= 2 && w * h > w + h) {
          emit_rectangle(i0, j0, i1, j1);
          for (int j = j0; j < j1; ++j)
            for (int i = i0; i < i1; ++i) done[map_.index(i, j)] = 1;
        } else {
          emit_cell(i0, j0);
          done[map_.index(i0, j0)] = 1;
        }
      }
  }

  const HeightMap& map_;
  std::vector<float> h_;  ///< heights after saddle removal
  float tau_;
  HeightMapMeshOptions options_;
  float bottom_ = 0;
  int corners_w_ = 0, corners_h_ = 0;
  std::vector<Corner> corners_;
  std::vector<int> vertex_ids_;
  TriangleMesh mesh_;
};

}  // namespace

MeshedHeightMap mesh_height_map(const HeightMap& map, const HeightMapMeshOptions& options) {
  if (map.width < 1 || map.height < 1)
    throw InputError("height map mesher: the grid is empty (" + std::to_string(map.width) + "x" +
                     std::to_string(map.height) + " cells)");
  if (map.count_valid() != map.num_cells())
    throw InputError("height map mesher: " + std::to_string(map.num_cells() - map.count_valid()) +
                     " cells have no height; fill holes before meshing");
  if (!(options.discontinuity_m >= 0))
    throw InputError("height map mesher: discontinuity_m must be >= 0, got " + std::to_string(options.discontinuity_m));
  return Mesher(map, options).run();
}

}  // namespace reconplan::proxy
