// `reconplan bench`: the performance record of the planner over chosen presets, as JSON that can
// be compared over time (version, machine and date included). Per preset it runs, each as a
// child process (this executable again, so that peak memory is per run):
//   - `reconplan plan`: seconds per stage, candidate evaluations per second of the optimizer,
//     final figures;
//   - `reconplan bench-engine` (the engine's own benchmark, issue 3): visibility rays per second
//     against the raw ray-casting rate, candidate evaluations per second in the optimizer's
//     pattern, bytes per observation ray.
//   reconplan bench --presets ny1-like,goth1-like --set sampling.density_per_m2=4 -o bench.json
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "reconplan/benchmark/child_process.h"
#include "reconplan/cli/command.h"
#include "reconplan/cli/common.h"
#include "reconplan/util/error.h"
#include "reconplan/version.h"

namespace reconplan::cli {
namespace {

struct BenchCommandOptions {
  ConfigOptions config;
  std::vector<std::string> presets = {"town-small"};
  std::string work_dir = "out/bench";
  std::string output;
  bool skip_engine = false;
};

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

std::vector<std::string> shared_args(const ConfigOptions& c) {
  std::vector<std::string> args;
  if (!c.config_file.empty()) args.insert(args.end(), {"-c", c.config_file});
  for (const std::string& s : c.overrides) args.insert(args.end(), {"--set", s});
  for (const std::string& p : c.plugin_paths) args.insert(args.end(), {"--plugin-path", p});
  return args;
}

/// Runs one child and fails with its log's path if it does not succeed.
ChildOutcome run_step(const std::vector<std::string>& args, const std::filesystem::path& log) {
  const ChildOutcome outcome = wait_child(start_child(current_executable(), args, log));
  if (outcome.exit_code != 0) {
    throw Error("bench: '" + args.front() + "' failed with exit code " + std::to_string(outcome.exit_code) +
                "; see " + log.string());
  }
  return outcome;
}

nlohmann::json bench_preset(const BenchCommandOptions& o, const std::string& preset) {
  const std::filesystem::path dir = std::filesystem::path(o.work_dir) / preset;
  std::filesystem::create_directories(dir);
  nlohmann::json result;

  std::vector<std::string> plan_args = {"plan"};
  for (const std::string& a : shared_args(o.config)) plan_args.push_back(a);
  plan_args.insert(plan_args.end(), {"--set", "scene.preset=" + preset, "-o", (dir / "plan").string()});
  spdlog::info("bench: {}: plan", preset);
  const ChildOutcome plan = run_step(plan_args, dir / "plan.log");
  const nlohmann::json summary = read_json(dir / "plan" / "summary.json");
  if (summary.is_null()) throw Error("bench: " + preset + ": the plan wrote no readable summary.json in " + dir.string());
  nlohmann::json p = {{"wall_s", plan.wall_s}, {"peak_memory_mb", plan.peak_memory_mb},
                      {"stages_s", summary["stages"]}, {"total_s", summary.value("total_seconds", 0.0)}};
  if (summary.contains("stage_memory_mb")) p["stage_memory_mb"] = summary["stage_memory_mb"];
  const auto& results = summary["results"];
  if (results.contains("engine")) p["engine"] = results["engine"];
  if (results.contains("optimize")) {
    const auto& opt = results["optimize"];
    const double seconds = summary["stages"].value("optimize", 0.0);
    const double evaluations = opt.value("candidate_evaluations", 0.0);
    p["optimize"] = {{"views", opt.value("views", 0)}, {"iterations", opt.value("iterations", 0)},
                     {"candidate_evaluations", evaluations},
                     {"candidate_evaluations_per_s", seconds > 0 ? evaluations / seconds : 0.0},
                     {"termination", opt.value("termination", "")}, {"figures", opt["figures"]}};
  }
  if (results.contains("initial_views")) p["initial_figures"] = results["initial_views"]["figures"];
  result["plan"] = p;

  if (!o.skip_engine) {
    std::vector<std::string> engine_args = {"bench-engine"};
    for (const std::string& a : shared_args(o.config)) engine_args.push_back(a);
    engine_args.insert(engine_args.end(), {"--scene", preset, "-o", (dir / "bench_engine.json").string()});
    spdlog::info("bench: {}: bench-engine", preset);
    const ChildOutcome engine = run_step(engine_args, dir / "bench_engine.log");
    nlohmann::json e = read_json(dir / "bench_engine.json");
    if (e.is_null()) throw Error("bench: " + preset + ": bench-engine wrote no readable JSON");
    nlohmann::json engine_json = {{"wall_s", engine.wall_s}, {"peak_memory_mb", engine.peak_memory_mb},
                                  {"visibility", e["visibility"]}, {"candidates", e["candidates"]},
                                  {"bytes_per_observation_ray", e["bytes_per_observation_ray"]},
                                  {"observation_rays", e["observation_rays"]}, {"views", e["views"]}};
    result["engine"] = engine_json;
  }
  return result;
}

int run_bench_command(const BenchCommandOptions& o) {
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  nlohmann::json out = {{"version", kVersion}, {"date", date},
                        {"machine", {{"host", host}, {"cpu", cpu_model()},
                                     {"hardware_threads", std::thread::hardware_concurrency()}}},
                        {"config", describe_config_origin(o.config)}, {"presets", nlohmann::json::object()}};
  for (const std::string& preset : o.presets) out["presets"][preset] = bench_preset(o, preset);
  const std::string text = out.dump(2);
  std::printf("%s\n", text.c_str());
  if (!o.output.empty()) {
    std::ofstream file(o.output);
    file << text << '\n';
    if (!file) throw InputError("cannot write " + o.output);
  }
  return 0;
}

const CommandRegistration kBench{
    "bench", "Performance record over presets: seconds per stage, rays/s, candidate evaluations/s, peak memory (JSON)",
    91, [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<BenchCommandOptions>();
      add_config_options(sub, o->config);
      sub.add_option("--presets", o->presets, "Built-in presets, e.g. --presets ny1-like,goth1-like")->delimiter(',');
      sub.add_option("--work-dir", o->work_dir, "Where the runs write their outputs (default out/bench)");
      sub.add_option("-o,--output", o->output, "Also write the JSON here");
      sub.add_flag("--skip-engine", o->skip_engine, "Skip bench-engine (only the plan runs)");
      return [o] { return run_bench_command(*o); };
    }};

}  // namespace
}  // namespace reconplan::cli
