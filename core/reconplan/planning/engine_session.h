#pragma once
// The engine session: scene proxy → surface samples → heuristic → backend, built once and shared
// by `reconplan evaluate` and the planning pipeline. The session owns everything the backend
// points to, so keep it alive (and at a fixed address: it is handed out as unique_ptr) while the
// backend is used.
//
// The `sampling` config section: SamplingOptions (docs/parameters.md lists its keys).
#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "reconplan/config/config_node.h"
#include "reconplan/config/parameters.h"
#include "reconplan/engine/backend.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/geometry/samples.h"
#include "reconplan/plugin/plugin_registry.h"
#include "reconplan/planning/initial_views.h"

namespace reconplan {

struct SamplingOptions {
  double density_per_m2 = 25.0;
  std::uint64_t seed = 1;
  bool observable_only = true;  ///< leave out samples inside or under other geometry
  SampleSelection selection;    ///< target triangles and area of interest (the planner sets them)
};
ParameterSchema sampling_schema();
/// `fallback_seed` is used when the section's seed is 0.
SamplingOptions sampling_options(const ParameterSet& params, std::uint64_t fallback_seed);

struct EngineSession {
  TriangleMesh proxy;
  SampleSet samples;
  Camera camera;
  EngineOptions options;
  std::shared_ptr<Heuristic> heuristic;   ///< set up for `camera`
  std::shared_ptr<Backend> backend;       ///< set up, no views yet
  std::string heuristic_name, backend_name;
  double setup_seconds = 0.0;             ///< sampling + backend setup
  nlohmann::json excluded;                ///< samples left out: unobservable (count, m²)

  double max_distance_m() const { return heuristic->max_distance_m(); }
  /// The proxy's footprint with its lowest point as the ground (for initial networks).
  NetworkArea area() const;
  /// Samples, proxy size, plugins and the backend's description.
  nlohmann::json describe() const;
};

/// The mesh of the config's `scene` section to plan on when no proxy stage runs: a preset's
/// sampling mesh (without the invisible base of the ground slab) or the user's mesh.
TriangleMesh scene_mesh_from_config(const ConfigNode& root);

/// Samples the proxy and sets up the given heuristic and backend.
std::unique_ptr<EngineSession> make_engine_session(TriangleMesh proxy, const Camera& camera,
                                                   const SamplingOptions& sampling, const EngineOptions& options,
                                                   std::shared_ptr<Heuristic> heuristic,
                                                   std::shared_ptr<Backend> backend);

/// The same from a configuration: sections `sampling`, `engine`, `heuristic` and `backend` (plugins
/// created through `registry`) and the top-level `seed`.
std::unique_ptr<EngineSession> make_engine_session(TriangleMesh proxy, const Camera& camera, const ConfigNode& root,
                                                   const PluginRegistry& registry);

}  // namespace reconplan
