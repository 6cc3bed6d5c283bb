#pragma once
// From scattered geometry to height maps: the maximum z per cell of points (a nadir point cloud,
// DSM pixels) or of triangle meshes (the simulated nadir capture of a ground-truth scene), and an
// estimate of a point cloud's ground sampling distance.
#include <cstdint>
#include <string>
#include <vector>

#include "reconplan/geometry/mesh.h"
#include "reconplan/proxy/height_map.h"

namespace reconplan::proxy {

/// An empty grid (all NaN) of cells of size `cell` whose cell centres start at `min_xy` and that
/// contains `max_xy`. Throws InputError naming `what` if the extent is not a proper area (zero
/// or non-finite width or height) or if the grid would have more than `max_cells` cells.
HeightMap grid_covering(const Vec2d& min_xy, const Vec2d& max_xy, double cell, std::int64_t max_cells,
                        const std::string& what);

/// Each point raises its cell to its z (points outside the grid are ignored).
void rasterize_points_max(HeightMap& map, const std::vector<Vec3f>& points);

/// Each cell becomes the highest point of the mesh over the cell: triangles are clipped exactly
/// against the cell square. With `inset` = 0 the squares are closed (a wall exactly on a cell
/// border raises both cells: conservative, for airspaces); a small positive inset (fraction of a
/// cell) attributes such a wall to neither side, as a real nadir capture would not see it.
void rasterize_mesh_max(HeightMap& map, const TriangleMesh& mesh, double inset = 0.0);

/// Median horizontal distance from a point to its nearest neighbour (exact duplicates ignored),
/// estimated from up to `max_samples` evenly spread points. 0 if it cannot be estimated.
double median_point_spacing(const std::vector<Vec3f>& points, std::size_t max_samples = 20000);

}  // namespace reconplan::proxy
