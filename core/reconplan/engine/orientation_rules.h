#pragma once
// The orientation search's rules (engine/orientation_search.h), written once for the host and the
// device: what an orientation scores (the samples in its frustum), how a direction is binned on the
// icosphere, which histogram peaks are too close to one taken already, and the refinement window on
// the yaw × pitch grid with the samples it can reach. The cpu backend's OrientationSearch and the
// cuda backend's search kernel differ only in how they loop and sum.
#include <cstdint>

#include "reconplan/engine/frustum.h"
#include "reconplan/engine/host_device.h"

namespace reconplan {

/// True if the direction (x, y, z) (world frame, need not be unit) lies in the frustum of the
/// orientation with rotation `r`: the samples an orientation scores.
RECONPLAN_HD bool direction_in_view(const CameraRotation& r, float x, float y, float z, FrustumShape f) {
  float cx, cy, cz;
  r.apply(x, y, z, &cx, &cy, &cz);
  return in_frustum(cx, cy, cz, f);
}

/// Cells per cube-map face edge of the icosphere's binning table.
inline constexpr int kIcosphereCubeCells = 64;

/// The icosphere's tables as flat arrays (host vectors or device buffers).
struct IcosphereView {
  /// Nearest vertex of each cell centre of a cube map (6 faces × kIcosphereCubeCells², face-major).
  const std::uint32_t* cube = nullptr;
  const std::uint32_t* neighbour_offset = nullptr;  ///< vertex v's neighbours: [offset[v], offset[v + 1])
  const std::uint32_t* neighbours = nullptr;
};

/// The histogram bin of a (non-zero) direction: the nearest vertex of its cube-map cell, which
/// differs from the nearest vertex only for directions within a cell of a bin boundary.
RECONPLAN_HD std::uint32_t icosphere_bin(const IcosphereView& t, float x, float y, float z) {
  const float ax = x < 0 ? -x : x, ay = y < 0 ? -y : y, az = z < 0 ? -z : z;
  int face;
  float u, v, m;
  if (ax >= ay && ax >= az) face = x > 0 ? 0 : 1, m = ax, u = y, v = z;
  else if (ay >= az) face = y > 0 ? 2 : 3, m = ay, u = x, v = z;
  else face = z > 0 ? 4 : 5, m = az, u = x, v = y;
  constexpr int n = kIcosphereCubeCells;
  const float inv = 0.5f * n / m;
  int iu = static_cast<int>((u + m) * inv), iv = static_cast<int>((v + m) * inv);
  iu = iu < 0 ? 0 : (iu >= n ? n - 1 : iu);
  iv = iv < 0 ? 0 : (iv >= n ? n - 1 : iv);
  return t.cube[(face * n + iv) * n + iu];
}

/// True if vertices v and w share an edge: a histogram peak next to one taken already is skipped.
RECONPLAN_HD bool icosphere_adjacent(const IcosphereView& t, std::uint32_t v, std::uint32_t w) {
  for (std::uint32_t k = t.neighbour_offset[v], e = t.neighbour_offset[v + 1]; k < e; ++k) {
    if (t.neighbours[k] == w) return true;
  }
  return false;
}

/// The yaw indices of a refinement window's pitch row, first + [0, count) wrapped: `steps` grid
/// steps each way, widened near the poles (where a yaw step moves the axis little) to at most half
/// a turn each way, the rectangle's symmetry at the pole.
struct YawSpan {
  int first, count;
};
RECONPLAN_HD YawSpan refinement_yaw_span(int num_yaw, int yaw0, int steps, double cos_pitch) {
  const double c = cos_pitch > 1e-3 ? cos_pitch : 1e-3;
  const int widened = static_cast<int>(ceil(steps / c));
  const int yaw_steps = num_yaw / 2 < widened ? num_yaw / 2 : widened;
  const int count = 2 * yaw_steps + 1 < num_yaw ? 2 * yaw_steps + 1 : num_yaw;
  return {yaw0 - yaw_steps, count};
}

/// cos of the largest angle from a window's peak axis at which a sample can still lie in one of
/// the window's frusta, whose axes are at most `max_axis_angle_rad` from it: ranking looks only
/// at the samples with direction · axis >= this.
RECONPLAN_HD double refinement_cos_limit(double max_axis_angle_rad, double half_diagonal_rad) {
  constexpr double kPi = 3.14159265358979323846;
  const double a = max_axis_angle_rad + half_diagonal_rad + 1e-3;
  return cos(a < kPi ? a : kPi);
}

}  // namespace reconplan
