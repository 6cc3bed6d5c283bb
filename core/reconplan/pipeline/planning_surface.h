#pragma once
// The part of the proxy that planning samples. A height-map proxy (nadir capture, point cloud,
// DSM, or a remeshed input) is closed with a bottom face and skirt walls along the border of the
// grid so that it is watertight for ray casting; those faces are artefacts no camera can or should
// see, and sampling them would count them as unseen surface forever. A mesh used as is keeps all
// its triangles (its down-facing faces may be real undersides of overhangs).
#include "reconplan/geometry/mesh.h"
#include "reconplan/proxy/proxy_builder.h"

namespace reconplan {

/// The proxy without its downward-facing faces and without the walls lying in the four vertical
/// planes of its bounding box that face outwards. Vertices are compacted.
TriangleMesh height_map_planning_surface(const TriangleMesh& proxy);

/// What planning samples for a proxy built with `options`: the height-map planning surface for
/// the sources that make height maps (nadir capture, point cloud, DSM, remeshed inputs), the mesh
/// itself otherwise. `reconplan plan` and the optimizer benchmark both plan on this.
TriangleMesh planning_surface(const proxy::Proxy& proxy, const proxy::ProxyOptions& options);

}  // namespace reconplan
