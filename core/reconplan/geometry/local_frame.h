#pragma once
// Input coordinates and the local frame. Meshes and clouds are stored in float, which keeps
// millimetres only within about ±16 km of zero; projected CRS coordinates (UTM northings of
// 5·10⁶ m, RD New, LV95) lose up to half a metre if they are rounded to float before the local
// origin is subtracted. Readers therefore parse coordinates in double, choose the origin from the
// double bounds and subtract it before the one rounding to float.
#include <span>
#include <vector>

#include "reconplan/geometry/types.h"

namespace reconplan {

/// Data whose horizontal coordinates reach beyond this many metres from zero are taken to be in a
/// projected CRS and are shifted to a local origin; local scenes (built-in presets, plans' own
/// outputs) stay as they are.
inline constexpr double kProjectedCoordinateThreshold_m = 1e5;

/// A local origin for data spanning [lo, hi]: the horizontal centre rounded to whole metres (so
/// the shift is exact in every format), z = 0 (heights stay absolute).
Vec3d local_origin_for(const Vec3d& lo, const Vec3d& hi);

/// The origin readers shift by: local_origin_for(bounds) when the points reach beyond
/// kProjectedCoordinateThreshold_m horizontally, else zero. Non-finite points are ignored.
Vec3d automatic_origin_for(std::span<const Vec3d> points);

/// points − origin, rounded once to float.
std::vector<Vec3f> to_local_float(std::span<const Vec3d> points, const Vec3d& origin);

}  // namespace reconplan
