#pragma once
// The ray caster of the renderer: a backend plugin (cpu by default, through the PluginRegistry)
// set up with the ground-truth mesh as its `proxy` and no samples, so that Backend::intersect
// gives closest hits against the ground truth. A heuristic is needed by EngineScene (the backend
// derives d_max from it); any heuristic plugin will do, smith2018 with defaults is used.
#include <memory>
#include <string>

#include "reconplan/engine/backend.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/plugin/plugin_registry.h"

namespace reconplan {

/// Owns everything the backend points to; keep it alive (it is handed out as unique_ptr) while rendering.
struct RenderBackend {
  TriangleMesh mesh;
  SampleSet no_samples;
  std::shared_ptr<Heuristic> heuristic;
  std::shared_ptr<Backend> backend;
};

/// Throws PluginError if the backend or the smith2018 heuristic is not available.
std::unique_ptr<RenderBackend> make_render_backend(const PluginRegistry& registry, TriangleMesh mesh,
                                                   const Camera& camera, const std::string& backend_name = "cpu",
                                                   int threads = 0);

}  // namespace reconplan
