#include "reconplan/pipeline/plan_pipeline.h"

#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "reconplan/airspace/min_distance_airspace.h"
#include "reconplan/airspace/takeoff_ceiling.h"
#include "reconplan/engine/engine_config.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/io/mesh_io.h"
#include "reconplan/io/view_io.h"
#include "reconplan/mission/plan_missions.h"
#include "reconplan/optimize/optimizer.h"
#include "reconplan/pipeline/camera_section.h"
#include "reconplan/pipeline/output_directory.h"
#include "reconplan/pipeline/plan_config.h"
#include "reconplan/pipeline/plan_engine.h"
#include "reconplan/pipeline/planning_surface.h"
#include "reconplan/pipeline/stage_timer.h"
#include "reconplan/planning/engine_session.h"
#include "reconplan/planning/evaluation_report.h"
#include "reconplan/planning/initial_views_config.h"
#include "reconplan/plot/svg_line_plot.h"
#include "reconplan/proxy/proxy_builder.h"
#include "reconplan/scene/scene_config.h"
#include "reconplan/tour/tour_solver.h"
#include "reconplan/trajectory/home.h"
#include "reconplan/trajectory/trajectory.h"
#include "reconplan/util/error.h"
#include "reconplan/util/termination.h"
#include "reconplan/util/text_file.h"
#include "reconplan/version.h"

namespace reconplan {
namespace {

const ConfigNode& section(const ConfigNode& root, const std::string& key) {
  static const ConfigNode null_node;
  const ConfigNode* node = root.find(key);
  return node ? *node : null_node;
}

std::filesystem::path output_dir_of(const ConfigNode& root, const PlanRunOptions& options) {
  if (!options.output_dir.empty()) return options.output_dir;
  const ConfigNode* node = root.find("output_dir");
  return node ? std::filesystem::path(node->text()) : std::filesystem::path("out/default");
}

nlohmann::json figures_json(const EngineFigures& figures, float h_max) {
  spdlog::info("{}", format_figures(figures, h_max));
  return to_json(figures);
}

/// objective.csv and objective.svg: the objective over the optimizer's iterations.
nlohmann::json write_objective_history(const std::filesystem::path& dir, const OptimizationResult& result) {
  std::ostringstream csv;
  csv << "iteration,elapsed_s,objective,num_unseen,fraction_h_ge_hmax\n";
  LineSeries series{"objective", {}, {}, false};
  for (const auto& r : result.history) {
    csv << r.iteration << ',' << r.elapsed_s << ',' << r.objective << ',' << r.num_unseen << ','
        << r.fraction_h_ge_hmax << '\n';
    series.x.push_back(static_cast<double>(r.iteration));
    series.y.push_back(r.objective);
  }
  write_text_file(dir / "objective.csv", csv.str());
  nlohmann::json files = {{"objective_csv", (dir / "objective.csv").string()}};
  if (!series.x.empty()) {
    write_line_plot_svg(dir / "objective.svg", LinePlot{"Objective over iterations", "iteration", "O", true, {series}});
    files["objective_svg"] = (dir / "objective.svg").string();
  }
  return files;
}

/// The stages, writing into `out` (the staging directory) and recording into `summary`.
void run_stages(const ConfigNode& root, const PluginRegistry& registry, const std::filesystem::path& out,
                const PlanRunOptions& options, nlohmann::json& summary) {
  const std::uint64_t seed = plan_seed(root);
  write_resolved_config(root, out / "config.yaml", options.config_origin);
  nlohmann::json& files = summary["outputs"];
  files["config"] = (out / "config.yaml").string();
  StageTimer stages(summary);

  // --- scene and proxy ----------------------------------------------------------------------
  const proxy::ProxyOptions proxy_opts = plan_proxy_options(root);
  summary["proxy_inputs"] = recorded_proxy_inputs(proxy_opts);
  std::optional<UrbanScene> scene;
  if (proxy_opts.source == proxy::ProxySource::NadirCapture) {
    stages.run("scene", [&] {
      scene = make_scene(bind_parameters(scene_schema(), section(root, "scene"), "scene"));
      write_mesh(out / "scene.ply", scene->mesh);
      files["scene"] = (out / "scene.ply").string();
      return nlohmann::json{{"preset", scene->preset}, {"seed", scene->seed}, {"buildings", scene->buildings.size()},
                            {"area_m2", scene->area_m2}, {"max_height_m", scene->max_height_m()},
                            {"triangles", scene->mesh.num_triangles()}, {"surface_area_m2", surface_area(scene->mesh)}};
    });
  } else {
    stages.skip("scene", std::string("the proxy is read from ") + proxy_opts.path.string());
  }
  proxy::Proxy proxy;
  stages.run("proxy", [&] {
    proxy = proxy::build_proxy(proxy_opts, scene ? &scene->mesh : nullptr);
    write_mesh(out / "proxy.ply", proxy.mesh);
    files["proxy"] = (out / "proxy.ply").string();
    return proxy.statistics;
  });

  // --- airspace -----------------------------------------------------------------------------
  std::unique_ptr<Airspace> airspace;
  stages.run("airspace", [&] {
    const ParameterSet params = bind_parameters(plan_airspace_schema(), section(root, "airspace"), "airspace");
    if (params.get_string("model") == "height_map") {
      airspace = proxy::build_height_map_airspace(proxy, proxy::height_map_airspace_options(params));
    } else {
      // The unfiltered data and every object (proxy_builder.h), with the input's ground if it has one.
      airspace = std::make_unique<MinDistanceAirspace>(proxy.obstacle_mesh(), min_distance_airspace_options(params),
                                                       proxy.ground);
    }
    if (const double above_takeoff = params.get_real("ceiling_above_takeoff_m"); above_takeoff > 0.0) {
      // The take-off point is the home the flights will use (given, or the automatic one, which
      // the cap does not move: it lies near the ground).
      const Vec3d takeoff = resolve_home(FlightOptions::from_config(section(root, "flights")), airspace.get());
      const double takeoff_ground = airspace->ground_height(takeoff.head<2>());
      airspace = std::make_unique<TakeoffCeilingAirspace>(std::move(airspace), takeoff_ground, above_takeoff);
    }
    nlohmann::json result = airspace->statistics();
    result["description"] = airspace->description();
    return result;
  });

  // --- engine: samples, heuristic, backend --------------------------------------------------------
  const ParameterSet camera_params = bind_parameters(camera_schema(), section(root, "camera"), "camera");
  const Camera camera = camera_from_parameters(camera_params);
  std::unique_ptr<EngineSession> session;
  stages.run("engine", [&] {
    // Views the camera's gimbal cannot point would be flown at its stop: refuse them up front.
    const ParameterSet engine_params = bind_parameters(engine_schema(), section(root, "engine"), "engine");
    const EngineOptions engine = engine_options(engine_params);
    const Gimbal gimbal = gimbal_from_parameters(camera_params);
    if (engine.min_pitch_deg < gimbal.min_pitch_deg || engine.max_pitch_deg > gimbal.max_pitch_deg) {
      engine_params.fail(engine.max_pitch_deg > gimbal.max_pitch_deg ? "max_pitch_deg" : "min_pitch_deg",
                         fmt::format("the pitch range [{}, {}] deg leaves the camera's gimbal range [{}, {}] deg; "
                                     "narrow it or set camera.min_gimbal_pitch_deg / max_gimbal_pitch_deg",
                                     engine.min_pitch_deg, engine.max_pitch_deg, gimbal.min_pitch_deg, gimbal.max_pitch_deg));
    }
    session = call_plugin(plugin_label(section(root, "backend"), "backend"),
                          [&] { return make_plan_engine(root, registry, proxy, proxy_opts, camera); });
    return session->describe();
  });
  Backend& backend = *session->backend;
  const float h_max = session->options.objective.h_max;

  // --- initial network ----------------------------------------------------------------------------
  std::vector<ViewPose> views;
  stages.run("initial_views", [&] {
    const ParameterSet params = bind_parameters(initial_views_schema(), section(root, "initial_views"), "initial_views");
    NetworkArea area = session->area();
    restrict_to_area(area, proxy.area_of_interest);
    InitialNetwork network = make_initial_views(params, area, camera, airspace.get());
    if (network.views.empty()) {
      throw InputError("the initial network has no view inside the safe airspace (check initial_views.altitude_m "
                       "against airspace.ceiling_above_ground_m and the scene)");
    }
    views = network.views;
    write_views(out / "initial_views.csv", views);
    files["initial_views"] = (out / "initial_views.csv").string();
    // Quadratic in the views per sample: minutes for a large network. Ctrl-C cuts it short
    // (pair_heuristic.h) and its unfinished figures are not reported.
    call_plugin(plugin_label(section(root, "backend"), "backend"), [&] { backend.set_views(views); });
    Termination::throw_if_cancelled("during the initial_views stage (initial_views.csv is kept, its figures are not)");
    nlohmann::json result{{"views", views.size()}, {"moved_into_airspace", network.moved}, {"dropped", network.dropped}};
    result["figures"] = figures_json(backend.figures(), h_max);
    result["outputs"] = write_evaluation_outputs(out, "initial_", session->samples, backend.sample_values(), h_max);
    return result;
  });

  // --- optimize -----------------------------------------------------------------------------
  const ConfigNode* optimizer_section = root.find("optimizer");
  if (section_disabled(optimizer_section)) {
    stages.skip("optimize", "no optimizer configured (optimizer: none)");
  } else {
    stages.run("optimize", [&] {
      const std::string who = plugin_label(*optimizer_section, "optimizer");
      auto optimizer = registry.create_from_config<Optimizer>(*optimizer_section, "optimizer");
      OptimizationProblem problem;
      problem.backend = &backend;
      problem.airspace = airspace.get();
      problem.camera = camera;
      problem.max_view_distance_m = session->max_distance_m();
      problem.initial_views = views;
      problem.scene_bounds = session->area().bounds;  // the initial network's footprint: baselines match it
      problem.samples = &session->samples;
      problem.seed = seed;
      problem.threads = session->options.threads;
      // The backend and heuristic plugins run inside the optimizer's calls.
      OptimizationResult result = call_plugin(who + " (or the backend it drives)", [&] {
        optimizer->setup(problem);
        return optimizer->solve(Termination());
      });
      for (const ViewPose& v : result.views) {
        if (!airspace->is_safe(v.position)) {
          throw Error("optimizer returned a view outside the safe airspace at (" + std::to_string(v.position.x()) +
                      ", " + std::to_string(v.position.y()) + ", " + std::to_string(v.position.z()) +
                      "): this is a bug, please report it with the config");
        }
      }
      views = result.views;
      nlohmann::json json{{"views", views.size()}, {"iterations", result.iterations},
                          {"candidate_evaluations", result.candidate_evaluations},
                          {"termination", result.termination_reason}, {"details", result.details}};
      if (Termination::cancel_requested()) {
        // Ctrl-C: the views so far and the objective history are kept (views.csv follows); a
        // fresh evaluation of them would be cut short (pair_heuristic.h), so no figures.
        json["outputs"] = write_objective_history(out, result);
        return json;
      }
      backend.set_views(views);
      json["figures"] = figures_json(backend.figures(), h_max);
      json["outputs"] = write_evaluation_outputs(out, "", session->samples, backend.sample_values(), h_max);
      json["outputs"].update(write_objective_history(out, result));
      // The engine's own counters (time in candidate evaluations and updates, rays, memory; for
      // the cuda backend the device memory peak), so a slow stage can be told apart.
      json["backend_statistics"] = backend.statistics();
      return json;
    });
  }
  write_views(out / "views.csv", views);
  write_views(out / "views.json", views);
  files["views"] = (out / "views.csv").string();
  files["views_json"] = (out / "views.json").string();

  // --- tour, trajectory, missions -------------------------------------------------------------
  const ConfigNode* tour_section = root.find("tour");
  if (section_disabled(tour_section)) {
    stages.skip("tour", "no tour solver configured (tour: none)");
    stages.skip("trajectory", "it needs a tour");
    stages.skip("missions", "they need a trajectory");
  } else {
    FlightOptions flight_options = FlightOptions::from_config(section(root, "flights"));
    flight_options.gimbal = gimbal_from_parameters(camera_params);  // the camera's gimbal limits the flights
    const TrajectoryOptions trajectory_options = TrajectoryOptions::from_config(section(root, "trajectory"));
    const Vec3d home = resolve_home(flight_options, airspace.get());
    TourResult tour;
    stages.run("tour", [&] {
      const std::string who = plugin_label(*tour_section, "tour");
      auto solver = registry.create_from_config<TourSolver>(*tour_section, "tour");
      TourProblem problem;
      for (const ViewPose& v : views) problem.stops.push_back(v.position);
      problem.home = home;
      problem.airspace = airspace.get();
      problem.seed = seed;
      tour = call_plugin(who, [&] {
        solver->setup(problem);
        return solver->solve(Termination());
      });
      return nlohmann::json{{"length_m", tour.length_m}, {"rerouted_legs", tour.rerouted_legs},
                            {"home", {home.x(), home.y(), home.z()}}, {"details", tour.details}};
    });
    Trajectory trajectory;
    stages.run("trajectory", [&] {
      trajectory = plan_trajectory(views, tour, airspace.get(), home, trajectory_options, flight_options);
      write_json_file(out / "trajectory.json", trajectory_to_json(trajectory), 1);
      files["trajectory"] = (out / "trajectory.json").string();
      nlohmann::json flights = nlohmann::json::array();
      for (const Flight& f : trajectory.flights) {
        flights.push_back({{"views", f.views.size()}, {"distance_m", f.distance_m}, {"duration_s", f.duration_s},
                           {"images", f.images}, {"routed_legs", f.routed_legs}});
      }
      return nlohmann::json{{"flights", flights}, {"distance_m", trajectory.distance_m},
                            {"duration_s", trajectory.duration_s}, {"images", trajectory.images},
                            {"details", trajectory.details}};
    });
    stages.run("missions", [&] {
      const MissionOptions mission = MissionOptions::from_config(section(root, "mission"));
      const MissionSummary written =
          write_missions(views, trajectory, camera, mission, flight_options, airspace->bounds(), out, &proxy.georeference);
      nlohmann::json list = nlohmann::json::array();
      for (const auto& f : written.files) list.push_back(f.string());
      files["missions"] = list;
      return written.to_json();
    });
  }

  files["summary"] = (out / "summary.json").string();
  summary["total_seconds"] = stages.total_seconds();
  // A stop requested during the last stage (the optimizer returned early) still makes the plan partial.
  Termination::throw_if_cancelled("during the last stage");
}

}  // namespace

PlanOutcome run_plan(const ConfigNode& root, const PlanRunOptions& options) {
  std::vector<std::filesystem::path> paths = options.plugin_paths;
  for (auto& p : plugin_search_paths(root)) paths.push_back(std::move(p));
  const PluginRegistry registry = PluginRegistry::discover(paths);
  for (const auto& problem : registry.problems()) spdlog::warn("plugin discovery: {}", problem);
  validate_plan_config(root, registry);

  PlanOutcome outcome;
  StagedOutputDirectory output(output_dir_of(root, options));
  outcome.output_dir = output.target();
  nlohmann::json& summary = outcome.summary;
  summary = {{"version", kVersion}, {"status", "running"}, {"config", root.to_json()},
             {"output_dir", output.target().string()}, {"stages", nlohmann::json::object()},
             {"results", nlohmann::json::object()}, {"outputs", nlohmann::json::object()}};
  try {
    run_stages(root, registry, output.staging(), options, summary);
  } catch (const Interrupted& e) {
    // Keep what finished (the optimized views so far, ...), marked as partial: summary.json
    // says so and the directory is <target>.partial, never the target itself.
    const std::filesystem::path kept = output.partial();
    summary["status"] = "interrupted";
    summary["partial"] = true;
    summary["interruption"] = e.what();
    output.rebase_paths(summary, kept);
    write_json_file(output.staging() / "summary.json", summary);
    const std::filesystem::path where = output.keep_partial();
    throw Interrupted(std::string(e.what()) + "; what finished is in " + where.string() +
                          " (summary.json: \"status\": \"interrupted\"); " +
                          (std::filesystem::exists(output.target()) ? "the earlier output in " + output.target().string() +
                                                                          " is unchanged"
                                                                    : "rerun to complete the plan"),
                      e.exit_code() - 128);
  }
  summary["status"] = "complete";
  output.rebase_paths(summary);
  write_json_file(output.staging() / "summary.json", summary);
  output.commit();
  return outcome;
}

}  // namespace reconplan
