// bench_optimize: the figures of the optimizer comparison (issue 6) — not a test.
//
// On each scene preset, planned as `reconplan plan` plans it (proxy and planning surface from the
// config, by default the simulated nadir capture), at equal view count: O, the fraction of samples with h ≥ h_max and the
// unseen fraction for the nadir grid (the config's initial_views), the oblique grid of the same
// count (paper Fig. 11), and the optimizers started from the nadir grid, with wall time,
// iterations and candidate evaluations.
//
//   bench_optimize [--scene NAME]... [--method nadir|oblique|simplex|nlopt]... [--set key=value]...
//                  [--opt key=value]... [--max-time S] [--start nadir|oblique] [-o results.json]
//
// --set overrides the config (as `reconplan plan --set`), e.g. sampling.density_per_m2=5;
// --opt sets an optimizer parameter for both optimizers (e.g. max_iterations=2000); --start picks
// the optimizers' initial network (default: the nadir grid, as in the paper).
// Defaults: the three presets town-small, ny1-like, goth1-like; all four methods.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "reconplan/airspace/min_distance_airspace.h"
#include "reconplan/config/config_node.h"
#include "reconplan/optimize/optimizer.h"
#include "reconplan/pipeline/planning_surface.h"
#include "reconplan/planning/engine_session.h"
#include "reconplan/planning/initial_views.h"
#include "reconplan/planning/initial_views_config.h"
#include "reconplan/plugin/plugin_registry.h"
#include "reconplan/proxy/proxy_builder.h"
#include "reconplan/scene/scene_config.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

struct BenchOptions {
  std::vector<std::string> scenes;
  std::vector<std::string> methods;
  std::vector<std::string> sets;
  std::vector<std::string> optimizer_params;
  double max_time_s = 0.0;
  std::string start = "nadir";  ///< initial network of the optimizers: nadir or oblique
  std::string output = "bench_optimize.json";
};

const ConfigNode& section(const ConfigNode& root, const char* key) {
  static const ConfigNode kNull;
  const ConfigNode* n = root.find(key);
  return n ? *n : kNull;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

nlohmann::json figures_row(const std::string& method, std::size_t views, const EngineFigures& f) {
  return {{"method", method},
          {"views", views},
          {"objective", f.objective},
          {"fraction_h_ge_hmax", f.fraction_h_ge_hmax},
          {"fraction_unseen", f.fraction_unseen},
          {"mean_h", f.mean_h}};
}

ConfigNode optimizer_section(const std::string& name, const BenchOptions& o) {
  std::string yaml = "plugin: " + name + "\n";
  for (const std::string& kv : o.optimizer_params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw ConfigError("--opt expects key=value, got '" + kv + "'");
    yaml += kv.substr(0, eq) + ": " + kv.substr(eq + 1) + "\n";
  }
  if (o.max_time_s > 0) yaml += "max_time_s: " + std::to_string(o.max_time_s) + "\n";
  return parse_yaml_string(yaml, "--opt");
}

nlohmann::json bench_scene(const std::string& scene, const BenchOptions& o, const PluginRegistry& registry) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> sets = {"scene.preset=" + scene};
  sets.insert(sets.end(), o.sets.begin(), o.sets.end());
  const ConfigNode root = default_config(sets);
  const Camera camera = camera_preset(root.at("camera").at("preset").as_string());
  // What `reconplan plan` plans on: the config's proxy (by default the simulated nadir capture of
  // the preset), sampled on its planning surface; the airspace keeps its distance to the proxy.
  const proxy::ProxyOptions proxy_opts = proxy::proxy_options(bind_parameters(proxy_schema(), section(root, "proxy"), "proxy"));
  std::optional<UrbanScene> ground_truth;
  if (proxy_opts.source == proxy::ProxySource::NadirCapture) {
    ground_truth = make_scene(bind_parameters(scene_schema(), section(root, "scene"), "scene"));
  }
  const proxy::Proxy proxy = proxy::build_proxy(proxy_opts, ground_truth ? &ground_truth->mesh : nullptr);
  auto session = make_engine_session(planning_surface(proxy, proxy_opts), camera, root, registry);
  const MinDistanceAirspace airspace(
      proxy.mesh, min_distance_airspace_options(bind_parameters(airspace_schema(), section(root, "airspace"), "airspace")));
  const ParameterSet ivp = bind_parameters(initial_views_schema(), section(root, "initial_views"), "initial_views");
  const InitialNetwork nadir = make_initial_views(ivp, session->area(), camera, &airspace);
  const std::uint64_t seed = root.has("seed") ? static_cast<std::uint64_t>(root.at("seed").as_int()) : 1;

  nlohmann::json out;
  out["scene"] = scene;
  out["engine"] = session->describe();
  out["setup_s"] = seconds_since(t0);
  out["d_max_m"] = session->max_distance_m();
  out["rows"] = nlohmann::json::array();
  spdlog::info("bench: {}: {} samples, nadir grid of {} views, d_max {} m", scene, session->samples.size(),
               nadir.views.size(), session->max_distance_m());

  const double altitude = network_altitude(NadirGridOptions{ivp.get_real("altitude_m"), ivp.get_real("target_gsd_m"),
                                                            ivp.get_real("forward_overlap"), ivp.get_real("side_overlap")},
                                           camera);
  const InitialNetwork oblique = oblique_grid(session->area(), nadir.views.size(), altitude, &airspace);
  out["optimizer_start"] = o.start;

  for (const std::string& method : o.methods) {
    const auto t = std::chrono::steady_clock::now();
    nlohmann::json row;
    if (method == "nadir") {
      session->backend->set_views(nadir.views);
      row = figures_row(method, nadir.views.size(), session->backend->figures());
    } else if (method == "oblique") {
      session->backend->set_views(oblique.views);
      row = figures_row(method, oblique.views.size(), session->backend->figures());
    } else {
      const ConfigNode node = optimizer_section(method, o);
      auto optimizer = registry.create_from_config<Optimizer>(node, "optimizer");
      OptimizationProblem problem;
      problem.backend = session->backend.get();
      problem.airspace = &airspace;
      problem.camera = camera;
      problem.max_view_distance_m = session->max_distance_m();
      problem.initial_views = o.start == "oblique" ? oblique.views : nadir.views;
      problem.scene_bounds = session->area().bounds;
      problem.samples = &session->samples;
      problem.seed = seed;
      optimizer->setup(problem);
      const OptimizationResult r = optimizer->solve(Termination());
      row = figures_row(method, r.views.size(), session->backend->figures());
      row["iterations"] = r.iterations;
      row["candidate_evaluations"] = r.candidate_evaluations;
      row["termination"] = r.termination_reason;
      row["mean_set_size"] = r.details.value("mean_set_size", 0.0);
      row["history"] = nlohmann::json::array();
      for (const IterationRecord& h : r.history) {
        row["history"].push_back({h.iteration, h.elapsed_s, h.objective, h.fraction_h_ge_hmax});
      }
    }
    row["wall_s"] = seconds_since(t);
    std::printf("%-11s %-8s views %4zu  O %12.1f  h>=h_max %6.2f%%  unseen %6.2f%%  %8.1f s%s\n", scene.c_str(),
                method.c_str(), row["views"].get<std::size_t>(), row["objective"].get<double>(),
                100.0 * row["fraction_h_ge_hmax"].get<double>(), 100.0 * row["fraction_unseen"].get<double>(),
                row["wall_s"].get<double>(),
                row.contains("iterations") ? ("  " + std::to_string(row["iterations"].get<std::uint64_t>()) + " it").c_str() : "");
    std::fflush(stdout);
    out["rows"].push_back(row);
  }
  out["total_s"] = seconds_since(t0);
  return out;
}

int run(int argc, char** argv) {
  BenchOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw ConfigError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--scene") o.scenes.push_back(value());
    else if (a == "--method") o.methods.push_back(value());
    else if (a == "--set") o.sets.push_back(value());
    else if (a == "--opt") o.optimizer_params.push_back(value());
    else if (a == "--max-time") o.max_time_s = std::stod(value());
    else if (a == "--start") {
      o.start = value();
      if (o.start != "nadir" && o.start != "oblique") throw ConfigError("--start must be nadir or oblique");
    }
    else if (a == "-o" || a == "--output") o.output = value();
    else if (a == "-h" || a == "--help") {
      std::puts("bench_optimize [--scene NAME]... [--method nadir|oblique|simplex|nlopt]... [--set key=value]...\n"
                "               [--opt key=value]... [--max-time S] [--start nadir|oblique] [-o results.json]");
      return 0;
    } else {
      throw ConfigError("unknown argument '" + a + "' (see --help)");
    }
  }
  if (o.scenes.empty()) o.scenes = {"town-small", "ny1-like", "goth1-like"};
  if (o.methods.empty()) o.methods = {"nadir", "oblique", "simplex", "nlopt"};
  const PluginRegistry registry = PluginRegistry::discover();
  nlohmann::json all = nlohmann::json::array();
  for (const std::string& scene : o.scenes) {
    all.push_back(bench_scene(scene, o, registry));
    std::ofstream(o.output) << all.dump(1) << "\n";  // keep partial results
  }
  return 0;
}

}  // namespace
}  // namespace reconplan

int main(int argc, char** argv) {
  try {
    return reconplan::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_optimize: %s\n", e.what());
    return 1;
  }
}
