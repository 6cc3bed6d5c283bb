#pragma once
// The part of the proxy that planning samples. A height-map proxy (nadir capture, point cloud,
// DSM, or a remeshed input) is closed with a bottom face and skirt walls along the border of the
// grid so that it is watertight for ray casting; those faces are artefacts no camera can or should
// see, and sampling them would count them as unseen surface forever. A mesh used as is keeps all
// its triangles (its down-facing faces may be real undersides of overhangs).
#include <cstdint>
#include <vector>

#include "reconplan/geometry/mesh.h"
#include "reconplan/geometry/samples.h"
#include "reconplan/planning/initial_views.h"
#include "reconplan/proxy/proxy_builder.h"

namespace reconplan {

/// The proxy without its downward-facing faces and without the walls lying in the four vertical
/// planes of its bounding box that face outwards. Vertices are compacted.
TriangleMesh height_map_planning_surface(const TriangleMesh& proxy);

/// What planning samples for a proxy built with `options`: the height-map planning surface for
/// the sources that make height maps (nadir capture, point cloud, DSM, remeshed inputs), the mesh
/// itself otherwise. `reconplan plan` and the optimizer benchmark both plan on this.
TriangleMesh planning_surface(const proxy::Proxy& proxy, const proxy::ProxyOptions& options);
/// Per triangle of planning_surface(): 1 where it is sampled (proxy.targets); empty: all.
std::vector<std::uint8_t> planning_targets(const proxy::Proxy& proxy, const proxy::ProxyOptions& options);

/// Limits sampling (the samples' bounds and exact test) or the initial network (the footprint and
/// which views it keeps) to the area of interest; nothing where there is none.
void restrict_to_area(SampleSelection& selection, const proxy::AreaOfInterest& area);
void restrict_to_area(NetworkArea& network, const proxy::AreaOfInterest& area);

}  // namespace reconplan
