#include "reconplan/airspace/ground_model.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <sstream>

#include "reconplan/util/error.h"

namespace reconplan {

double GroundGrid::height_at(const Vec2d& xy) const {
  const double fx = std::clamp((xy.x() - origin.x()) / spacing, 0.0, static_cast<double>(nx - 1));
  const double fy = std::clamp((xy.y() - origin.y()) / spacing, 0.0, static_cast<double>(ny - 1));
  const int i = std::min(static_cast<int>(fx), std::max(nx - 2, 0));
  const int j = std::min(static_cast<int>(fy), std::max(ny - 2, 0));
  const int i1 = std::min(i + 1, nx - 1), j1 = std::min(j + 1, ny - 1);
  const double u = fx - i, v = fy - j;
  return (1 - u) * (1 - v) * at(i, j) + u * (1 - v) * at(i1, j) + (1 - u) * v * at(i, j1) + u * v * at(i1, j1);
}

std::pair<float, float> GroundGrid::range() const {
  const auto [lo, hi] = std::minmax_element(heights.begin(), heights.end());
  return {*lo, *hi};
}

GroundSlopes ground_slopes(const GroundGrid& g) {
  GroundSlopes out;
  const int cx = std::max(g.nx - 1, 1), cy = std::max(g.ny - 1, 1);
  // Slope of each cell: its steepest edge along x and along y, combined as a gradient norm bound.
  std::vector<float> cell(static_cast<std::size_t>(cx) * cy, 0.0f);
  for (int j = 0; j < cy; ++j)
    for (int i = 0; i < cx; ++i) {
      const int i1 = std::min(i + 1, g.nx - 1), j1 = std::min(j + 1, g.ny - 1);
      const double sx = std::max(std::abs(g.at(i1, j) - g.at(i, j)), std::abs(g.at(i1, j1) - g.at(i, j1))) / g.spacing;
      const double sy = std::max(std::abs(g.at(i, j1) - g.at(i, j)), std::abs(g.at(i1, j1) - g.at(i1, j))) / g.spacing;
      const double s = std::hypot(sx, sy);
      cell[static_cast<std::size_t>(j) * cx + i] = static_cast<float>(s);
      out.global = std::max(out.global, s);
    }
  // Rounded up a little so that float storage never understates the bound.
  out.neighbourhood = square_filter(cell, cx, cy, 1, false);
  for (float& s : out.neighbourhood) s = s * 1.0001f + 1e-6f;
  out.global = out.global * 1.0001 + 1e-6;
  return out;
}

namespace {

/// Sliding minimum/maximum of `n` values read with `get(k)` and written with `put(k, v)`.
template <class Get, class Put>
void sliding_1d(int n, int radius, bool minimum, Get get, Put put) {
  std::deque<int> window;  // indices whose values are monotone (increasing for minimum)
  auto better = [&](float a, float b) { return minimum ? a <= b : a >= b; };
  int next = 0;  // next index to enter the window
  for (int k = 0; k < n; ++k) {
    const int hi = std::min(n - 1, k + radius);
    for (; next <= hi; ++next) {
      const float v = get(next);
      while (!window.empty() && better(v, get(window.back()))) window.pop_back();
      window.push_back(next);
    }
    while (window.front() < k - radius) window.pop_front();
    put(k, get(window.front()));
  }
}

}  // namespace

std::vector<float> square_filter(const std::vector<float>& values, int nx, int ny, int radius, bool minimum) {
  if (radius <= 0) return values;
  std::vector<float> rows(values.size()), out(values.size());
  for (int j = 0; j < ny; ++j) {
    const std::size_t base = static_cast<std::size_t>(j) * nx;
    sliding_1d(nx, radius, minimum, [&](int i) { return values[base + i]; }, [&](int i, float v) { rows[base + i] = v; });
  }
  for (int i = 0; i < nx; ++i) {
    sliding_1d(ny, radius, minimum, [&](int j) { return rows[static_cast<std::size_t>(j) * nx + i]; },
               [&](int j, float v) { out[static_cast<std::size_t>(j) * nx + i] = v; });
  }
  return out;
}

GroundGrid ground_by_opening(const GroundGrid& surface, double radius_m) {
  if (surface.empty()) throw InputError("ground model: the surface grid is empty");
  for (float h : surface.heights)
    if (!std::isfinite(h)) throw Error("ground_by_opening: the surface grid has a non-finite height (a programming error)");
  GroundGrid ground = surface;
  const int radius = static_cast<int>(std::ceil(std::max(radius_m, 0.0) / surface.spacing - 1e-9));
  // Windows cut off at the border would lower a slope rising towards it by slope × window: the
  // grid is first extended by the radius, continuing the mean slope of the last `radius` nodes
  // where it rises (a slope falling towards the border needs nothing, and continuing it would
  // sink the border wherever a building stands `radius` nodes inside).
  const int nx = surface.nx + 2 * radius, ny = surface.ny + 2 * radius;
  std::vector<float> padded(static_cast<std::size_t>(nx) * ny);
  const auto extend = [&](int n, int k, const auto& value) {  // value(k) for k in [0, n)
    if (k >= 0 && k < n) return static_cast<double>(value(k));
    const int edge = k < 0 ? 0 : n - 1, inner = k < 0 ? std::min(n - 1, radius) : std::max(0, n - 1 - radius);
    const double slope =
        edge == inner ? 0.0 : std::max(0.0, (value(edge) - value(inner)) / double(std::abs(edge - inner)));
    return value(edge) + slope * std::abs(k - edge);
  };
  std::vector<double> rows(static_cast<std::size_t>(nx) * surface.ny);
  for (int j = 0; j < surface.ny; ++j)
    for (int i = 0; i < nx; ++i)
      rows[static_cast<std::size_t>(j) * nx + i] = extend(surface.nx, i - radius, [&](int k) { return surface.at(k, j); });
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      padded[static_cast<std::size_t>(j) * nx + i] = static_cast<float>(
          extend(surface.ny, j - radius, [&](int k) { return rows[static_cast<std::size_t>(k) * nx + i]; }));
  const std::vector<float> opened = square_filter(square_filter(padded, nx, ny, radius, true), nx, ny, radius, false);
  for (int j = 0; j < surface.ny; ++j)
    for (int i = 0; i < surface.nx; ++i)
      ground.at(i, j) = std::min(surface.at(i, j), opened[static_cast<std::size_t>(j + radius) * nx + i + radius]);
  std::ostringstream s;
  s << "opening of the top surface, window " << 2 * radius_m << " m";
  ground.source = surface.source.empty() ? s.str() : surface.source + ", " + s.str();
  return ground;
}

}  // namespace reconplan
