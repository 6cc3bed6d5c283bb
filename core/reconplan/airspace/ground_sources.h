#pragma once
// Ground models taken directly from terrain in the data (issue 16), where the data has it:
//   - the ground class of a classified point cloud (ASPRS class 2, e.g. from a LAS file),
//   - the TINRelief (terrain) objects of a CityJSON model.
// Both give a GroundGrid (ground_model.h) over a box: nodes covered by the data take the data's
// lowest height there; the others take the height of the nearest covered node (grid distance),
// so the terrain continues flat beyond its edge instead of dropping to the scene's lowest point.
#include <string>
#include <vector>

#include "reconplan/airspace/ground_model.h"
#include "reconplan/geometry/mesh.h"

namespace reconplan {

/// Node spacing for a ground grid over an extent: at least `finest_m`, at most 1024 nodes a side.
double ground_grid_spacing(const Vec2d& lo, const Vec2d& hi, double finest_m);

/// The lowest of the points that fall into each node's cell (nodes at lo + spacing · (i, j)).
/// Returns an empty grid when no point is finite and inside.
GroundGrid ground_from_points(const std::vector<Vec3f>& points, const Vec2d& lo, const Vec2d& hi, double spacing,
                              std::string source);

/// The height of the surface of `triangles` (indices into mesh) at each node, the lowest where
/// several cover it (a TIN is one layer; overlaps keep the conservative ground). Returns an empty
/// grid when no node is covered.
GroundGrid ground_from_triangles(const TriangleMesh& mesh, const std::vector<std::size_t>& triangles, const Vec2d& lo,
                                 const Vec2d& hi, double spacing, std::string source);

}  // namespace reconplan
