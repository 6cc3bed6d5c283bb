#include "reconplan/benchmark/sweep_run.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include <spdlog/spdlog.h>

#include "reconplan/benchmark/child_process.h"
#include "reconplan/plot/svg_line_plot.h"
#include "reconplan/util/error.h"
#include "reconplan/util/json_integer.h"
#include "reconplan/util/progress.h"

namespace reconplan {
namespace {

std::string member_path(const std::string& source, const std::string& where, const char* key) {
  return "'" + source + "': " + (where.empty() ? std::string(key) : where + "." + key);
}

/// object[key] if present; InputError if it is there but not a JSON object.
const nlohmann::json* object_member(const nlohmann::json& object, const char* key, const std::string& source,
                                    const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) return nullptr;
  if (!it->is_object()) {
    throw InputError(member_path(source, where, key) + ": expected an object, found " + it->type_name());
  }
  return &*it;
}

double number_member(const nlohmann::json& object, const char* key, const std::string& source,
                     const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) return 0.0;
  if (!it->is_number() || !std::isfinite(it->get<double>())) {
    throw InputError(member_path(source, where, key) + ": expected a finite number, found " +
                     (it->is_number() ? it->dump() : std::string(it->type_name())));
  }
  return it->get<double>();
}


std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

const std::vector<std::string>& sweep_stage_names() {
  static const std::vector<std::string> names = {"scene", "proxy", "airspace", "engine", "initial_views",
                                                 "optimize", "tour", "trajectory", "missions"};
  return names;
}

std::optional<SweepFigures> sweep_figures(const nlohmann::json& summary, const std::string& source) {
  if (!summary.is_object()) {
    throw InputError("'" + source + "': expected a JSON object (a reconplan summary), found " + summary.type_name());
  }
  const nlohmann::json* results = object_member(summary, "results", source, "");
  if (results == nullptr) return std::nullopt;
  const nlohmann::json* figures = nullptr;
  std::string figures_at;
  std::optional<std::uint64_t> views;
  for (const char* stage : {"optimize", "initial_views"}) {
    const nlohmann::json* results_of_stage = object_member(*results, stage, source, "results");
    if (results_of_stage == nullptr) continue;
    const std::string where = std::string("results.") + stage;
    if (figures == nullptr) {
      figures = object_member(*results_of_stage, "figures", source, where);
      figures_at = where + ".figures";
    }
    if (!views && results_of_stage->contains("views")) views = json_integer_or<std::uint64_t>(*results_of_stage, "views", 0, "'" + source + "': " + where);
  }
  if (figures == nullptr) return std::nullopt;
  SweepFigures f;
  f.objective = number_member(*figures, "objective", source, figures_at);
  f.fraction_h_ge_hmax = number_member(*figures, "fraction_h_ge_hmax", source, figures_at);
  f.fraction_unseen = number_member(*figures, "fraction_unseen", source, figures_at);
  f.num_unseen = json_integer_or<std::uint64_t>(*figures, "num_unseen", 0, "'" + source + "': " + figures_at);
  f.views = static_cast<std::size_t>(views.value_or(0));
  if (const nlohmann::json* initial = object_member(*results, "initial_views", source, "results")) {
    if (const nlohmann::json* initial_figures = object_member(*initial, "figures", source, "results.initial_views")) {
      f.initial_objective = number_member(*initial_figures, "objective", source, "results.initial_views.figures");
    }
  }
  if (const nlohmann::json* stages = object_member(summary, "stages", source, "")) {
    for (const std::string& stage : sweep_stage_names()) {
      if (stages->contains(stage)) f.stage_seconds[stage] = number_member(*stages, stage.c_str(), source, "stages");
    }
  }
  return f;
}

SweepRow collect_sweep_row(const SweepRunSpec& run, const std::filesystem::path& output_dir, int exit_code,
                           double wall_s) {
  SweepRow row;
  row.run = run;
  row.exit_code = exit_code;
  row.wall_s = wall_s;
  const std::filesystem::path path = output_dir / run.name / "summary.json";
  if (exit_code != 0 || !std::filesystem::is_regular_file(path)) return row;
  try {
    std::ifstream in(path);
    row.summary = nlohmann::json::parse(in);
    row.figures = sweep_figures(row.summary, path.string());
  } catch (const InputError& e) {
    spdlog::warn("sweep: {}: {}; the run counts as failed", run.name, e.what());
    row.exit_code = -1;
  } catch (const std::exception& e) {
    spdlog::warn("sweep: {}: unreadable summary {}: {}", run.name, path.string(), e.what());
    row.exit_code = row.exit_code ? row.exit_code : -1;
  }
  return row;
}

std::vector<SweepRow> run_sweep(const std::filesystem::path& executable, const SweepPlan& plan,
                                const std::vector<SweepRunSpec>& runs, const std::filesystem::path& output_dir) {
  std::error_code ec;
  std::filesystem::create_directories(output_dir, ec);
  if (!std::filesystem::is_directory(output_dir)) {
    throw InputError("sweep: cannot create the output directory '" + output_dir.string() + "': " + ec.message());
  }
  std::vector<SweepRow> rows(runs.size());
  std::vector<ChildProcess> running;
  std::map<pid_t, std::size_t> run_of;
  std::size_t next = 0, done = 0;
  Progress progress("sweep", runs.size());
  while (done < runs.size()) {
    while (next < runs.size() && static_cast<int>(running.size()) < plan.parallel) {
      const SweepRunSpec& run = runs[next];
      // The plan creates (and replaces) its own directory: the log lives beside it, not in it.
      const std::filesystem::path dir = output_dir / run.name;
      std::vector<std::string> args = {"plan"};
      if (!plan.config.empty()) args.insert(args.end(), {"-c", plan.config.string()});
      for (const std::string& o : run.overrides) args.insert(args.end(), {"--set", o});
      for (const std::string& p : plan.plugin_paths) args.insert(args.end(), {"--plugin-path", p});
      args.insert(args.end(), {"-o", dir.string()});
      running.push_back(start_child(executable, args, output_dir / (run.name + ".log.txt")));
      run_of[running.back().pid] = next++;
    }
    const ChildOutcome outcome = wait_any_child(running);
    const std::size_t index = run_of.at(outcome.pid);
    rows[index] = collect_sweep_row(runs[index], output_dir, outcome.exit_code, outcome.wall_s);
    rows[index].peak_memory_mb = outcome.peak_memory_mb;
    if (outcome.exit_code != 0) {
      spdlog::warn("sweep: {} failed (exit {}), see {}", runs[index].name, outcome.exit_code,
                   (output_dir / (runs[index].name + ".log.txt")).string());
    }
    progress.update(++done, runs[index].name + (outcome.exit_code == 0 ? " ok" : " FAILED"));
  }
  progress.finish();
  return rows;
}

std::string sweep_csv(const SweepPlan& plan, const std::vector<SweepRow>& rows) {
  std::ostringstream out;
  out << "run";
  for (const SweepAxis& axis : plan.axes) out << ',' << csv_field(axis.key);
  out << ",seed,status,objective,fraction_h_ge_hmax,fraction_unseen,num_unseen,views,initial_objective,wall_s,peak_memory_mb";
  for (const std::string& stage : sweep_stage_names()) out << ",stage_" << stage << "_s";
  out << '\n';
  for (const SweepRow& row : rows) {
    out << row.run.name;
    for (const std::string& v : row.run.axis_values) out << ',' << csv_field(v);
    out << ',' << row.run.seed << ',' << (row.exit_code == 0 ? "ok" : "failed(" + std::to_string(row.exit_code) + ")");
    const SweepFigures* f = row.exit_code == 0 && row.figures ? &*row.figures : nullptr;
    if (f) {
      out << ',' << f->objective << ',' << f->fraction_h_ge_hmax << ',' << f->fraction_unseen << ','
          << f->num_unseen << ',' << f->views << ',' << f->initial_objective;
    } else {
      out << ",,,,,,";
    }
    out << ',' << row.wall_s << ',' << row.peak_memory_mb;
    for (const std::string& stage : sweep_stage_names()) {
      out << ',';
      if (f && f->stage_seconds.count(stage)) out << f->stage_seconds.at(stage);
    }
    out << '\n';
  }
  return out.str();
}

std::vector<std::filesystem::path> write_sweep_plots(const SweepPlan& plan, const std::vector<SweepRow>& rows,
                                                     const std::filesystem::path& dir) {
  // Series: the values of every axis except those that only set the view count (numbers), so that
  // a method's points over view counts form one line.
  std::vector<bool> is_series_axis(plan.axes.size(), true);
  for (std::size_t a = 0; a < plan.axes.size(); ++a) {
    bool numeric = true;
    for (const std::string& v : plan.axes[a].values) {
      char* end = nullptr;
      std::strtod(v.c_str(), &end);
      numeric = numeric && end && *end == '\0';
    }
    is_series_axis[a] = !numeric;
  }
  struct Point { double objective = 0, fraction = 0, seconds = 0; int n = 0; };
  std::map<std::string, std::map<double, Point>> series;
  for (const SweepRow& row : rows) {
    const SweepFigures* f = row.exit_code == 0 && row.figures ? &*row.figures : nullptr;
    if (!f) continue;
    std::string name;
    for (std::size_t a = 0; a < plan.axes.size(); ++a) {
      if (is_series_axis[a]) name += (name.empty() ? "" : " ") + row.run.axis_values[a];
    }
    if (name.empty()) name = "runs";
    Point& p = series[name][static_cast<double>(f->views)];
    const auto optimize_s = f->stage_seconds.find("optimize");
    p.objective += f->objective;
    p.fraction += f->fraction_h_ge_hmax;
    p.seconds += optimize_s != f->stage_seconds.end() ? optimize_s->second : 0.0;
    ++p.n;
  }
  if (series.empty()) return {};
  LinePlot objective{"Objective against view count", "views", "O", false, {}};
  LinePlot fraction{"Samples with h >= h_max", "views", "fraction", false, {}};
  LinePlot seconds{"Planning (optimize stage) time", "views", "seconds", false, {}};
  for (const auto& [name, points] : series) {
    LineSeries o{name, {}, {}, true}, fr{name, {}, {}, true}, s{name, {}, {}, true};
    for (const auto& [views, p] : points) {
      o.x.push_back(views), o.y.push_back(p.objective / p.n);
      fr.x.push_back(views), fr.y.push_back(p.fraction / p.n);
      s.x.push_back(views), s.y.push_back(p.seconds / p.n);
    }
    objective.series.push_back(o), fraction.series.push_back(fr), seconds.series.push_back(s);
  }
  std::vector<std::filesystem::path> written = {dir / "objective_vs_views.svg", dir / "fraction_vs_views.svg",
                                                dir / "time_vs_views.svg"};
  write_line_plot_svg(written[0], objective);
  write_line_plot_svg(written[1], fraction);
  write_line_plot_svg(written[2], seconds);
  return written;
}

}  // namespace reconplan
