// `reconplan evaluate`: the engine's figures for a view set on a scene — |U|, the distribution of
// h, the fractions with h >= h_max and h >= 1 and O — printed and written to summary.json, with
// the samples as a PLY coloured by h (Fig. 10) and a histogram of h as SVG.
//
// The view set is a pose file (CSV or JSON, columns in reconplan/io/view_io.h) or, without
// --views, the initial network of the config's `initial_views` section (nadir grid, oblique grid
// or uniform; --pattern, --count and --altitude override it).
//
// `reconplan evaluate PLAN_DIR` scores a plan's output directory as the plan did: its resolved
// config.yaml, its proxy rebuilt from the inputs its summary.json records (the same samples, as
// plan_engine.h builds them) and its views.csv, so the figures equal those in its summary.json
// (which are printed beside them). A config whose proxy is an input file (proxy.source mesh,
// point_cloud, dsm, cityjson) is scored on that proxy's samples too, as `plan` would score it.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "reconplan/cli/command.h"
#include "reconplan/cli/common.h"
#include "reconplan/io/view_io.h"
#include "reconplan/pipeline/camera_section.h"
#include "reconplan/pipeline/output_directory.h"
#include "reconplan/pipeline/plan_engine.h"
#include "reconplan/planning/engine_session.h"
#include "reconplan/planning/evaluation_report.h"
#include "reconplan/planning/initial_views_config.h"
#include "reconplan/util/error.h"
#include "reconplan/util/termination.h"
#include "reconplan/util/text_file.h"

namespace reconplan::cli {
namespace {

struct EvaluateOptions {
  std::string plan_dir;    ///< a `reconplan plan` output directory
  ConfigOptions config;
  std::string scene;       ///< preset name or mesh path
  std::string views;       ///< pose file
  std::string pattern;
  long long count = -1;
  double altitude_m = 0.0;
  std::string output;
};

void add_scene_and_network_overrides(const EvaluateOptions& o, std::vector<std::string>& sets) {
  if (!o.scene.empty()) {
    const std::filesystem::path p(o.scene);
    const bool is_file = p.has_extension() || std::filesystem::exists(p);
    sets.push_back(is_file ? "scene.mesh=\"" + std::filesystem::absolute(p).string() + "\"" : "scene.preset=" + o.scene);
  }
  if (!o.pattern.empty()) sets.push_back("initial_views.pattern=" + o.pattern);
  if (o.count >= 0) sets.push_back("initial_views.count=" + std::to_string(o.count));
  if (o.altitude_m > 0) sets.push_back("initial_views.altitude_m=" + std::to_string(o.altitude_m));
}

const ConfigNode& section(const ConfigNode& root, const char* key) {
  static const ConfigNode kNull;
  const ConfigNode* n = root.find(key);
  return n ? *n : kNull;
}

/// A plan's output directory: the files evaluate needs from it, or an error naming what is missing.
std::filesystem::path plan_file(const std::filesystem::path& dir, const char* name) {
  const std::filesystem::path file = dir / name;
  if (!std::filesystem::is_regular_file(file))
    throw InputError("evaluate: '" + dir.string() + "' is not a complete plan output directory: it has no " + name +
                     " (give the -o directory of a finished 'reconplan plan' run)");
  return file;
}

nlohmann::json plan_summary(const std::filesystem::path& dir) {
  const std::filesystem::path file = plan_file(dir, "summary.json");
  std::ifstream in(file);
  nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (summary.is_discarded() || !summary.is_object())
    throw InputError("evaluate: " + file.string() + " is not a plan summary (invalid JSON); rerun the plan");
  return summary;
}

/// The figures the plan recorded for its final views: the optimize stage's, or the initial
/// network's where the plan ran no optimizer; null where the summary has neither.
nlohmann::json planned_figures(const nlohmann::json& summary) {
  const auto results = summary.find("results");
  if (results == summary.end() || !results->is_object()) return nullptr;
  for (const char* stage : {"optimize", "initial_views"})
    if (const auto s = results->find(stage); s != results->end() && s->is_object())
      if (const auto f = s->find("figures"); f != s->end()) return *f;
  return nullptr;
}

/// The engine a plan optimises against: its proxy (from the config's input, or for a plan
/// directory from the input paths its summary records as absolute) and plan_engine.h's samples,
/// so targets, area of interest and the observable filter select what the plan selected.
std::unique_ptr<EngineSession> plan_session(const nlohmann::json& plan, const ConfigNode& root,
                                            const PluginRegistry& registry, const Camera& camera) {
  proxy::ProxyOptions options = plan_proxy_options(root);
  if (plan.is_object()) use_recorded_proxy_inputs(options, plan.value("proxy_inputs", nlohmann::json()));
  return make_plan_engine(root, registry, build_plan_proxy(root, options), options, camera);
}

/// A config whose proxy is an input file is scored on that proxy, as `plan` does; a built-in
/// scene (nadir_capture, or --scene) is scored on the scene's own mesh, the ground truth.
bool scores_the_proxy(const ConfigNode& root) {
  const ConfigNode* proxy = root.find("proxy");
  const ConfigNode* source = proxy ? proxy->find("source") : nullptr;
  return source && source->as_string() != proxy::proxy_source_name(proxy::ProxySource::NadirCapture);
}

int run_evaluate(EvaluateOptions o) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool of_plan = !o.plan_dir.empty();
  if (of_plan) {
    if (!o.scene.empty()) throw ConfigError("evaluate: --scene cannot be combined with PLAN_DIR (the plan's proxy is used)");
    if (o.config.config_file.empty()) o.config.config_file = plan_file(o.plan_dir, "config.yaml").string();
    if (o.views.empty() && o.pattern.empty() && o.count < 0 && o.altitude_m <= 0)
      o.views = plan_file(o.plan_dir, "views.csv").string();
  }
  add_scene_and_network_overrides(o, o.config.overrides);
  const ConfigNode root = load_config_from_options(o.config);
  const std::filesystem::path out_dir =
      !o.output.empty() ? std::filesystem::path(o.output)
      : of_plan         ? std::filesystem::path(o.plan_dir) / "evaluate"
                        : std::filesystem::path(root.has("output_dir") ? root.at("output_dir").as_string() : "out") /
                              "evaluate";
  // Written into a staging directory and renamed into place when complete (output_directory.h),
  // so that a failed or interrupted evaluation never leaves a directory that looks complete.
  StagedOutputDirectory output(out_dir);
  if (of_plan) output.refuse_to_replace(o.plan_dir, "plan directory");
  output.refuse_to_replace(o.views, "view file");
  const PluginRegistry registry = discover_plugins(o.config, root);
  const Camera camera = camera_from_parameters(bind_parameters(camera_schema(), section(root, "camera"), "camera"));
  const nlohmann::json plan = of_plan ? plan_summary(o.plan_dir) : nlohmann::json();
  auto session = of_plan || (o.scene.empty() && scores_the_proxy(root)) ? plan_session(plan, root, registry, camera)
                         : make_engine_session(scene_mesh_from_config(root), camera, root, registry);

  std::vector<ViewPose> views;
  nlohmann::json view_source;
  if (!o.views.empty()) {
    views = read_views(o.views);
    view_source = {{"file", o.views}};
  } else {
    const ParameterSet p = bind_parameters(initial_views_schema(), section(root, "initial_views"), "initial_views");
    const InitialNetwork net = make_initial_views(p, session->area(), camera);
    views = net.views;
    view_source = p.to_json();
  }
  if (views.empty()) throw InputError("evaluate: the view set is empty");
  view_source["count"] = views.size();

  const auto t1 = std::chrono::steady_clock::now();
  session->backend->set_views(views);
  const double set_views_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const EngineFigures figures = session->backend->figures();
  const std::vector<float> h = session->backend->sample_values();

  const float h_max = session->options.objective.h_max;
  nlohmann::json summary;
  summary["command"] = "evaluate";
  summary["config"] = describe_config_origin(o.config);
  summary["scene"] = section(root, "scene").to_json();
  summary["views"] = view_source;
  summary["engine"] = session->describe();
  summary["figures"] = to_json(figures);
  summary["h_max"] = h_max;
  const std::filesystem::path& staging = output.staging();
  summary["outputs"] = write_evaluation_outputs(staging, "", session->samples, h, h_max);
  write_views(staging / "views.csv", views);
  summary["outputs"]["views_csv"] = (staging / "views.csv").string();
  summary["statistics"] = session->backend->statistics();
  const nlohmann::json planned = of_plan ? planned_figures(plan) : nlohmann::json();
  if (of_plan) {
    summary["plan_dir"] = o.plan_dir;
    summary["planned_figures"] = planned;
  }
  summary["seconds"] = {{"set_views", set_views_s},
                        {"total", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
  output.rebase_paths(summary);
  write_json_file(staging / "summary.json", summary);
  Termination::throw_if_cancelled("before the evaluation was complete; nothing was written");
  output.commit();

  std::printf("%s\n", format_figures(figures, h_max).c_str());
  if (of_plan && !planned.is_null()) {
    const bool same = planned == summary["figures"];
    std::printf("plan        %s\n", same ? "the same figures as the plan's summary.json"
                                         : "DIFFERENT from the plan's summary.json (see planned_figures)");
    if (!same) spdlog::warn("evaluate: the figures differ from those the plan recorded in summary.json");
  }
  std::printf("written     %s\n", output.target().string().c_str());
  return 0;
}

const CommandRegistration kEvaluate{
    "evaluate", "Figures of a view set (file, initial network or a plan directory) on a scene: |U|, h, O, PLY, histogram", 40,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<EvaluateOptions>();
      sub.add_option("plan_dir", o->plan_dir,
                     "A 'reconplan plan' output directory: its config.yaml, proxy.ply and views.csv are scored "
                     "as the plan scored them")
          ->check(CLI::ExistingDirectory);
      add_config_options(sub, o->config);
      sub.add_option("--scene", o->scene, "Built-in preset name or a mesh file (sets scene.preset / scene.mesh)");
      sub.add_option("--views", o->views, "Pose file (.csv or .json: x,y,z,yaw_deg,pitch_deg); default: initial_views")
          ->check(CLI::ExistingFile);
      sub.add_option("--pattern", o->pattern, "Initial network: nadir_grid, oblique_grid or uniform")
          ->check(CLI::IsMember({"nadir_grid", "oblique_grid", "uniform"}));
      sub.add_option("--count", o->count, "Views of the oblique_grid / uniform network (0: nadir grid's count)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--altitude", o->altitude_m, "Altitude of the initial network above ground (m)")
          ->check(CLI::PositiveNumber);
      sub.add_option("-o,--output", o->output, "Output directory (default: <output_dir>/evaluate)");
      return [o] { return run_evaluate(*o); };
    }};

}  // namespace
}  // namespace reconplan::cli
