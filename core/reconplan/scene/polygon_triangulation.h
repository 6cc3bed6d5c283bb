#pragma once
// Triangulation of a simple polygon with holes by ear clipping (holes are first joined to the
// outer ring by bridge edges). Used by the scene generator for every planar face: ground lots
// with building footprints cut out, roofs with a tower or courtyard, walls with the openings where
// a bridge, canopy or balcony is attached.
//
// Collinear vertices are kept: every input vertex is a corner of at least one output triangle, so
// a neighbouring face that shares a subdivided edge still meets this face without T-junctions.
// No output triangle has (near) zero area.
#include <array>
#include <vector>

#include "reconplan/geometry/types.h"

namespace reconplan::scene {

/// Triangles as indices into the concatenation outer ++ holes[0] ++ holes[1] ++ ..., each
/// counter-clockwise in the plane. The rings may be given in either orientation; the holes must
/// lie strictly inside the outer ring and be disjoint. Throws reconplan::Error if the input is
/// not a valid polygon (self-intersecting rings, a hole outside).
std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Vec2d>& outer,
                                                    const std::vector<std::vector<Vec2d>>& holes = {});

/// Signed area (positive for a counter-clockwise ring).
double signed_area(const std::vector<Vec2d>& ring);

}  // namespace reconplan::scene
