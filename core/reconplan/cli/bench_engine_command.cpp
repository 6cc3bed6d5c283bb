// `reconplan bench-engine`: performance figures of a backend (any, by name) on a built-in preset:
//   - visibility rays per second of the engine next to the backend's raw ray-casting rate on the
//     same rays (Backend::microbenchmark; for cpu: rtcOccluded1), target >= 50 %;
//   - candidate evaluations per second with the orientation search, in the optimizer's pattern
//     (deactivate a view, evaluate a batch of nearby candidates, activate the best);
//   - memory per observation ray (target <= 16 B).
// A benchmark, not a test: it prints JSON and writes it to --output if given.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "reconplan/cli/command.h"
#include "reconplan/cli/common.h"
#include "reconplan/pipeline/camera_section.h"
#include "reconplan/planning/engine_session.h"
#include "reconplan/planning/initial_views_config.h"
#include "reconplan/util/error.h"

namespace reconplan::cli {
namespace {

struct BenchOptions {
  ConfigOptions config;
  std::string scene = "town-small";
  std::string backend;
  int moves = 40;            ///< views moved in the optimizer pattern
  int batch = 10;            ///< candidates per move
  int repetitions = 1;
  double step_m = 5.0;       ///< candidate offsets from the view (uniform in ±step_m)
  std::string output;
};

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run_bench(BenchOptions o) {
  o.config.overrides.push_back("scene.preset=" + o.scene);
  if (!o.backend.empty()) o.config.overrides.push_back("backend.plugin=" + o.backend);
  const ConfigNode root = load_config_from_options(o.config);
  static const ConfigNode kNull;
  auto section = [&](const char* key) -> const ConfigNode& {
    const ConfigNode* n = root.find(key);
    return n ? *n : kNull;
  };
  const PluginRegistry registry = discover_plugins(o.config, root);
  const Camera camera = camera_from_parameters(bind_parameters(camera_schema(), section("camera"), "camera"));
  auto session = make_engine_session(scene_mesh_from_config(root), camera, root, registry);
  Backend& backend = *session->backend;
  const InitialNetwork net = make_initial_views(
      bind_parameters(initial_views_schema(), section("initial_views"), "initial_views"), session->area(), camera);
  if (net.views.empty()) throw InputError("bench-engine: the initial network is empty");

  nlohmann::json out;
  out["scene"] = o.scene;
  out["engine"] = session->describe();
  out["views"] = net.views.size();

  auto t0 = std::chrono::steady_clock::now();
  backend.set_views(net.views);
  const double set_views_s = since(t0);
  const EngineFigures f = backend.figures();
  out["set_views_seconds"] = set_views_s;
  out["observation_rays"] = f.num_observation_rays;
  out["observation_bytes"] = f.observation_bytes;
  out["bytes_per_observation_ray"] = f.num_observation_rays ? double(f.observation_bytes) / f.num_observation_rays : 0.0;
  out["initial_figures"] = to_json(f);

  spdlog::info("bench-engine: visibility micro-benchmark over {} views", net.views.size());
  out["visibility"] = backend.microbenchmark({{"repetitions", o.repetitions}});

  // The optimizer's pattern: deactivate a view, evaluate candidates around it, activate the best.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> offset(-o.step_m, o.step_m);
  std::uniform_int_distribution<std::size_t> pick(0, net.views.size() - 1);
  std::vector<CandidateQuery> queries(static_cast<std::size_t>(o.batch));
  std::vector<CandidateResult> results(queries.size());
  double eval_s = 0.0, update_s = 0.0;
  std::size_t evaluated = 0, improved = 0;
  const double o_before = backend.objective();
  for (int m = 0; m < o.moves; ++m) {
    const auto id = static_cast<std::uint32_t>(pick(rng));
    const ViewPose current = backend.view(id);
    t0 = std::chrono::steady_clock::now();
    backend.deactivate_views({&id, 1});
    update_s += since(t0);
    queries[0] = {current.position, false, current.yaw_deg, current.pitch_deg};
    for (std::size_t k = 1; k < queries.size(); ++k) {
      queries[k] = CandidateQuery{};
      queries[k].position = current.position + Vec3d(offset(rng), offset(rng), 0.5 * offset(rng));
    }
    t0 = std::chrono::steady_clock::now();
    backend.evaluate_candidates(queries, results);
    eval_s += since(t0);
    evaluated += queries.size();
    std::size_t best = 0;
    for (std::size_t k = 1; k < results.size(); ++k) {
      if (results[k].delta_objective < results[best].delta_objective) best = k;
    }
    improved += best != 0;
    t0 = std::chrono::steady_clock::now();
    backend.activate_views({&id, 1}, {&results[best].pose, 1});
    update_s += since(t0);
  }
  out["candidates"] = {{"evaluated", evaluated},
                       {"seconds", eval_s},
                       {"per_second", eval_s > 0 ? evaluated / eval_s : 0.0},
                       {"batch", o.batch},
                       {"moves", o.moves},
                       {"moves_improved", improved},
                       {"update_seconds", update_s},
                       {"updates_per_second", update_s > 0 ? 2 * o.moves / update_s : 0.0},
                       {"objective_before", o_before},
                       {"objective_after", backend.objective()}};
  out["statistics"] = backend.statistics();
  const std::string text = out.dump(2);
  std::printf("%s\n", text.c_str());
  if (!o.output.empty()) {
    std::ofstream file(o.output);
    if (!file) throw InputError("cannot write " + o.output);
    file << text << "\n";
  }
  return 0;
}

const CommandRegistration kBenchEngine{
    "bench-engine", "Benchmark a backend: visibility rays/s vs raw, candidate evaluations/s, bytes per ray", 90,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<BenchOptions>();
      add_config_options(sub, o->config);
      sub.add_option("--scene", o->scene, "Built-in preset (default town-small)");
      sub.add_option("--backend", o->backend, "Backend plugin (default: the config's, cpu)");
      sub.add_option("--moves", o->moves, "View moves in the optimizer pattern")->check(CLI::PositiveNumber);
      sub.add_option("--batch", o->batch, "Candidates evaluated per move")->check(CLI::Range(2, 100000));
      sub.add_option("--repetitions", o->repetitions, "Repetitions of the visibility timing")->check(CLI::PositiveNumber);
      sub.add_option("--step", o->step_m, "Candidate offsets from the view, metres")->check(CLI::PositiveNumber);
      sub.add_option("-o,--output", o->output, "Also write the JSON here");
      return [o] { return run_bench(*o); };
    }};

}  // namespace
}  // namespace reconplan::cli
