#pragma once
// Meshes a height map directly into a closed, watertight 2.5D triangle mesh (§4.1's proxy): the
// top surface, vertical walls at height discontinuities, side walls along the border and a bottom
// face, so that every edge is shared by exactly two consistently oriented triangles.
//
// How it stays closed. Vertices live on the vertical lines through the grid corners. At a corner,
// the four cells around it are grouped: neighbours across an edge whose heights differ by at most
// `discontinuity_m` join a group (the top surface is continuous there), and each group has one
// vertex, at the highest height of its cells. A cell's top face joins its four corner vertices, so
// continuous neighbours share edges. Across an edge whose cells belong to different groups, a
// vertical wall closes the gap; its sides run along the corner lines through every vertex lying
// between its ends, so the walls meet each other without T-junctions. This pairs every vertical
// edge with exactly one other wall, except at a "saddle" (two diagonal cells both higher than the
// other two, all four discontinuous), where four walls would meet; saddles are removed first by
// raising the higher of the two low cells to the lower of the two high ones (a conservative
// change: the proxy only grows).
//
// Simplification keeps that structure: maximal rectangles of cells whose tops lie in one plane
// (flat ground, flat and pitched roofs) and share their corner vertices become one polygon
// through every corner on its boundary (so neighbours still meet it vertex to vertex),
// triangulated as a fan around its centre. Interior vertices disappear; a planar w×h region
// costs 2(w+h) triangles instead of 2wh.
#include <cstddef>

#include "reconplan/geometry/mesh.h"
#include "reconplan/proxy/height_map.h"

namespace reconplan::proxy {

struct HeightMapMeshOptions {
  /// Height step between neighbouring cells above which a vertical wall is built; below it the
  /// surface is continuous (sloped roofs stay smooth). 0 gives the pure "stack of columns".
  double discontinuity_m = 0.0;
  /// Merge planar regions into large polygons.
  bool simplify = true;
};

struct MeshedHeightMap {
  TriangleMesh mesh;
  /// Per cell, the highest point of the mesh over the closed cell (its top face's corners, which
  /// may be higher than the cell's own height next to a continuous higher neighbour). Everything
  /// of the mesh lies in the union of the columns cell × (−∞, surface_max], which is what a
  /// conservative airspace needs.
  HeightMap surface_max;
  std::size_t triangles_unsimplified = 0;  ///< what the mesh would have without simplification
  std::size_t saddles_raised = 0;          ///< cells raised to remove saddles
  double bottom_z = 0.0;                   ///< height of the bottom face
};

/// All cells must be valid (fill holes first) and the grid at least 1×1; throws InputError otherwise.
MeshedHeightMap mesh_height_map(const HeightMap& map, const HeightMapMeshOptions& options = {});

}  // namespace reconplan::proxy
