#include "reconplan/trajectory/leg_router.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

#include "reconplan/util/error.h"

namespace reconplan {

LegRouter::LegRouter(const Airspace& airspace, double resolution_m, std::size_t max_expansions)
    : airspace_(airspace), resolution_(resolution_m), max_expansions_(max_expansions) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw ConfigError("trajectory: route_resolution_m must be positive, got " + std::to_string(resolution_m));
  }
  const Box3d bounds = airspace.bounds();
  if (bounds.isEmpty() || !bounds.min().allFinite() || !bounds.max().allFinite()) {
    throw InputError("trajectory: the airspace has empty or infinite bounds; cannot route legs in it");
  }
  origin_ = bounds.min() + Vec3d::Constant(0.5 * resolution_);
  const Vec3d extent = bounds.max() - bounds.min();
  nx_ = std::max(1, static_cast<int>(std::floor(extent.x() / resolution_)));
  ny_ = std::max(1, static_cast<int>(std::floor(extent.y() / resolution_)));
  nz_ = std::max(1, static_cast<int>(std::floor(extent.z() / resolution_)));
}

LegRouter::Cell LegRouter::cell_index(int i, int j, int k) const {
  if (i < 0 || j < 0 || k < 0 || i >= nx_ || j >= ny_ || k >= nz_) return -1;
  return (static_cast<Cell>(k) * ny_ + j) * nx_ + i;
}

Vec3d LegRouter::cell_center(Cell c) const {
  const int i = static_cast<int>(c % nx_);
  const int j = static_cast<int>((c / nx_) % ny_);
  const int k = static_cast<int>(c / (static_cast<Cell>(nx_) * ny_));
  return origin_ + resolution_ * Vec3d(i, j, k);
}

double LegRouter::cell_clearance(Cell c) const {
  auto it = clearance_cache_.find(c);
  if (it != clearance_cache_.end()) return it->second;
  const Vec3d p = cell_center(c);
  const double value = airspace_.is_safe(p) ? std::max(airspace_.clearance(p), 1e-9) : -1.0;
  clearance_cache_.emplace(c, value);
  return value;
}

bool LegRouter::edge_safe(Cell from, Cell to) const {
  const double cf = cell_clearance(from), ct = cell_clearance(to);
  if (cf <= 0.0 || ct <= 0.0) return false;
  const double length = (cell_center(from) - cell_center(to)).norm();
  // The ball of radius clearance around an end point is safe; it covers the whole edge.
  if (cf > length || ct > length) return true;
  return airspace_.is_segment_safe(cell_center(from), cell_center(to));
}

std::vector<LegRouter::Cell> LegRouter::attach(const Vec3d& p) const {
  std::vector<Cell> cells;
  const Vec3d g = (p - origin_) / resolution_;
  const int i0 = static_cast<int>(std::floor(g.x())), j0 = static_cast<int>(std::floor(g.y())),
            k0 = static_cast<int>(std::floor(g.z()));
  // The enclosing cell corners first, then a wider ring (points close to obstacles).
  for (int radius = 1; radius <= 3 && cells.empty(); ++radius) {
    for (int dk = 1 - radius; dk <= radius; ++dk) {
      for (int dj = 1 - radius; dj <= radius; ++dj) {
        for (int di = 1 - radius; di <= radius; ++di) {
          const Cell c = cell_index(i0 + di, j0 + dj, k0 + dk);
          if (c < 0 || cell_clearance(c) <= 0.0) continue;
          if (airspace_.is_segment_safe(p, cell_center(c))) cells.push_back(c);
        }
      }
    }
  }
  return cells;
}

std::optional<std::vector<Vec3d>> LegRouter::route(const Vec3d& a, const Vec3d& b) const {
  if (!airspace_.is_safe(a) || !airspace_.is_safe(b)) return std::nullopt;
  if (airspace_.is_segment_safe(a, b)) return std::vector<Vec3d>{a, b};
  const auto starts = attach(a);
  const auto goals = attach(b);
  if (starts.empty() || goals.empty()) return std::nullopt;

  // A* from the start cells (cost: distance from a) to any goal cell (plus the distance to b).
  struct Entry {
    double f;
    Cell cell;
    bool operator>(const Entry& o) const { return f > o.f || (f == o.f && cell > o.cell); }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  std::unordered_map<Cell, double> g;
  std::unordered_map<Cell, Cell> parent;
  std::unordered_map<Cell, char> goal_cell;
  for (Cell c : goals) goal_cell[c] = 1;
  auto heuristic = [&](Cell c) { return (cell_center(c) - b).norm(); };
  for (Cell c : starts) {
    const double cost = (cell_center(c) - a).norm();
    if (!g.count(c) || cost < g[c]) {
      g[c] = cost;
      parent[c] = -1;
      open.push({cost + heuristic(c), c});
    }
  }
  std::unordered_map<Cell, char> closed;
  Cell reached = -1;
  std::size_t expansions = 0;
  while (!open.empty()) {
    const Entry top = open.top();
    open.pop();
    if (closed.count(top.cell)) continue;
    closed[top.cell] = 1;
    if (goal_cell.count(top.cell)) {
      reached = top.cell;
      break;
    }
    if (++expansions > max_expansions_) break;
    const Cell c = top.cell;
    const int i = static_cast<int>(c % nx_), j = static_cast<int>((c / nx_) % ny_),
              k = static_cast<int>(c / (static_cast<Cell>(nx_) * ny_));
    for (int dk = -1; dk <= 1; ++dk) {
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0 && dk == 0) continue;
          const Cell n = cell_index(i + di, j + dj, k + dk);
          if (n < 0 || closed.count(n)) continue;
          const double step = resolution_ * std::sqrt(double(di * di + dj * dj + dk * dk));
          const double cost = g[c] + step;
          auto it = g.find(n);
          if (it != g.end() && it->second <= cost) continue;
          if (!edge_safe(c, n)) continue;
          g[n] = cost;
          parent[n] = c;
          open.push({cost + heuristic(n), n});
        }
      }
    }
  }
  if (reached < 0) return std::nullopt;
  std::vector<Vec3d> path{b};
  for (Cell c = reached; c >= 0; c = parent[c]) path.push_back(cell_center(c));
  path.push_back(a);
  std::reverse(path.begin(), path.end());
  return shortcut(path);
}

std::vector<Vec3d> LegRouter::shortcut(const std::vector<Vec3d>& polyline) const {
  if (polyline.size() <= 2) return polyline;
  std::vector<Vec3d> result{polyline.front()};
  std::size_t i = 0;
  while (i + 1 < polyline.size()) {
    // The farthest vertex reachable from vertex i in a straight safe line.
    std::size_t j = polyline.size() - 1;
    while (j > i + 1 && !airspace_.is_segment_safe(polyline[i], polyline[j])) --j;
    result.push_back(polyline[j]);
    i = j;
  }
  return result;
}

}  // namespace reconplan
