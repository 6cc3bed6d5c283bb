#include "reconplan/benchmark/render_backend.h"

namespace reconplan {

std::unique_ptr<RenderBackend> make_render_backend(const PluginRegistry& registry, TriangleMesh mesh,
                                                   const Camera& camera, const std::string& backend_name, int threads) {
  auto rb = std::make_unique<RenderBackend>();
  rb->mesh = std::move(mesh);
  validate_mesh(rb->mesh, "ground-truth mesh");
  const PluginInfo& heuristic = registry.get(PluginKind::Heuristic, "smith2018");
  rb->heuristic = registry.create<Heuristic>("smith2018", default_parameters(heuristic.schema, "heuristic 'smith2018'"));
  rb->heuristic->setup(camera);
  const PluginInfo& backend = registry.get(PluginKind::Backend, backend_name);
  rb->backend = registry.create<Backend>(backend_name,
                                         default_parameters(backend.schema, "backend '" + backend_name + "'"));
  EngineScene scene;
  scene.proxy = &rb->mesh;
  scene.samples = &rb->no_samples;
  scene.camera = camera;
  scene.heuristic = rb->heuristic;
  scene.options.threads = threads;
  rb->backend->setup(scene);
  return rb;
}

}  // namespace reconplan
