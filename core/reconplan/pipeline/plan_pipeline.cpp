#include "reconplan/pipeline/plan_pipeline.h"

#include <fstream>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "reconplan/airspace/min_distance_airspace.h"
#include "reconplan/engine/engine_config.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/geometry/mesh_io.h"
#include "reconplan/io/view_io.h"
#include "reconplan/mission/plan_missions.h"
#include "reconplan/optimize/optimizer.h"
#include "reconplan/pipeline/camera_section.h"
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
#include "reconplan/version.h"

namespace reconplan {
namespace {

const ConfigNode& section(const ConfigNode& root, const std::string& key) {
  static const ConfigNode null_node;
  const ConfigNode* node = root.find(key);
  return node ? *node : null_node;
}

/// Directory that relative paths of a parameter are resolved against: the config file that set it.
std::filesystem::path base_dir_of(const ParameterSet& params, const std::string& name) {
  const std::filesystem::path file = params.location(name).file;
  if (!file.empty() && std::filesystem::is_regular_file(file)) return file.parent_path();
  return {};
}

std::filesystem::path output_dir_of(const ConfigNode& root, const PlanRunOptions& options) {
  if (!options.output_dir.empty()) return options.output_dir;
  const ConfigNode* node = root.find("output_dir");
  return node ? std::filesystem::path(node->text()) : std::filesystem::path("out/default");
}

void create_output_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError("cannot create the output directory '" + dir.string() + "': " + ec.message() +
                     " (set output_dir in the config or pass -o DIR)");
  }
}

nlohmann::json figures_json(const EngineFigures& figures, float h_max) {
  spdlog::info("{}", format_figures(figures, h_max));
  return to_json(figures);
}

/// objective.csv and objective.svg: the objective over the optimizer's iterations.
nlohmann::json write_objective_history(const std::filesystem::path& dir, const OptimizationResult& result) {
  std::ofstream csv(dir / "objective.csv");
  csv << "iteration,elapsed_s,objective,num_unseen,fraction_h_ge_hmax\n";
  LineSeries series{"objective", {}, {}, false};
  for (const auto& r : result.history) {
    csv << r.iteration << ',' << r.elapsed_s << ',' << r.objective << ',' << r.num_unseen << ','
        << r.fraction_h_ge_hmax << '\n';
    series.x.push_back(static_cast<double>(r.iteration));
    series.y.push_back(r.objective);
  }
  nlohmann::json files = {{"objective_csv", (dir / "objective.csv").string()}};
  if (!series.x.empty()) {
    write_line_plot_svg(dir / "objective.svg", LinePlot{"Objective over iterations", "iteration", "O", true, {series}});
    files["objective_svg"] = (dir / "objective.svg").string();
  }
  return files;
}

}  // namespace

PlanOutcome run_plan(const ConfigNode& root, const PlanRunOptions& options) {
  std::vector<std::filesystem::path> paths = options.plugin_paths;
  for (auto& p : plugin_search_paths(root)) paths.push_back(std::move(p));
  const PluginRegistry registry = PluginRegistry::discover(paths);
  validate_plan_config(root, registry);

  const std::uint64_t seed = plan_seed(root);
  PlanOutcome outcome;
  outcome.output_dir = output_dir_of(root, options);
  const std::filesystem::path& out = outcome.output_dir;
  create_output_dir(out);
  write_resolved_config(root, out / "config.yaml", options.config_origin);

  nlohmann::json& summary = outcome.summary;
  summary = {{"version", kVersion}, {"config", root.to_json()}, {"output_dir", out.string()},
             {"stages", nlohmann::json::object()}, {"results", nlohmann::json::object()}};
  nlohmann::json& files = summary["outputs"];
  files["config"] = (out / "config.yaml").string();
  StageTimer stages(summary);

  // --- scene and proxy ----------------------------------------------------------------------
  const ParameterSet proxy_params = bind_parameters(proxy_schema(), section(root, "proxy"), "proxy");
  const proxy::ProxyOptions proxy_opts = proxy::proxy_options(proxy_params, base_dir_of(proxy_params, "path"));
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
    session = make_plan_engine(root, registry, proxy, proxy_opts, camera);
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
    backend.set_views(views);
    write_views(out / "initial_views.csv", views);
    files["initial_views"] = (out / "initial_views.csv").string();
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
      optimizer->setup(problem);
      OptimizationResult result = optimizer->solve(Termination());
      for (const ViewPose& v : result.views) {
        if (!airspace->is_safe(v.position)) {
          throw Error("optimizer returned a view outside the safe airspace at (" + std::to_string(v.position.x()) +
                      ", " + std::to_string(v.position.y()) + ", " + std::to_string(v.position.z()) +
                      "): this is a bug, please report it with the config");
        }
      }
      views = result.views;
      backend.set_views(views);
      nlohmann::json json{{"views", views.size()}, {"iterations", result.iterations},
                          {"candidate_evaluations", result.candidate_evaluations},
                          {"termination", result.termination_reason}, {"details", result.details}};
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
      auto solver = registry.create_from_config<TourSolver>(*tour_section, "tour");
      TourProblem problem;
      for (const ViewPose& v : views) problem.stops.push_back(v.position);
      problem.home = home;
      problem.airspace = airspace.get();
      problem.seed = seed;
      solver->setup(problem);
      tour = solver->solve(Termination());
      return nlohmann::json{{"length_m", tour.length_m}, {"rerouted_legs", tour.rerouted_legs},
                            {"home", {home.x(), home.y(), home.z()}}, {"details", tour.details}};
    });
    Trajectory trajectory;
    stages.run("trajectory", [&] {
      trajectory = plan_trajectory(views, tour, airspace.get(), home, trajectory_options, flight_options);
      std::ofstream(out / "trajectory.json") << trajectory_to_json(trajectory).dump(1) << '\n';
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
  std::ofstream summary_file(out / "summary.json");
  summary_file << summary.dump(2) << '\n';
  if (!summary_file) throw InputError("cannot write '" + (out / "summary.json").string() + "' (disk full?)");
  return outcome;
}

}  // namespace reconplan
