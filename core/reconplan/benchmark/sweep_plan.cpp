#include "reconplan/benchmark/sweep_plan.h"

#include <cstdio>
#include <set>

#include "reconplan/config/config_node.h"
#include "reconplan/config/parameters.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

std::string where(const ConfigNode& node) { return node.location().str(); }

std::vector<std::string> scalar_list(const ConfigNode& node, const std::string& what) {
  std::vector<std::string> out;
  if (node.is_scalar()) {
    out.push_back(node.text());
  } else if (node.is_sequence()) {
    for (const ConfigNode& item : node.items()) {
      if (!item.is_scalar()) throw ConfigError(where(item) + ": " + what + ": values must be scalars");
      out.push_back(item.text());
    }
  } else {
    throw ConfigError(where(node) + ": " + what + ": a value or a list of values expected");
  }
  if (out.empty()) throw ConfigError(where(node) + ": " + what + ": the list is empty");
  return out;
}

}  // namespace

SweepPlan read_sweep_plan(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError("sweep file '" + path.string() + "' does not exist (see configs/sweeps/ for examples)");
  }
  const ConfigNode root = parse_yaml_file(path);
  if (!root.is_map()) throw ConfigError(where(root) + ": a sweep file is a map with keys config, set, axes, seeds, parallel");
  SweepPlan plan;
  for (const std::string& key : root.keys()) {
    const ConfigNode& value = root.at(key);
    if (key == "config") {
      std::filesystem::path config = value.text();
      if (config.is_relative()) config = path.parent_path() / config;
      plan.config = config;
    } else if (key == "set") {
      plan.shared_overrides = scalar_list(value, "set");
    } else if (key == "axes") {
      if (!value.is_map()) throw ConfigError(where(value) + ": axes: a map of config key → list of values expected");
      for (const std::string& axis : value.keys()) plan.axes.push_back({axis, scalar_list(value.at(axis), "axes." + axis)});
    } else if (key == "seeds") {
      plan.seeds.clear();
      for (const std::string& s : scalar_list(value, "seeds")) {
        try {
          const long long seed = std::stoll(s);
          if (seed < 0) throw std::invalid_argument("negative");
          plan.seeds.push_back(static_cast<std::uint64_t>(seed));
        } catch (const std::exception&) {
          throw ConfigError(where(value) + ": seeds: '" + s + "' is not a non-negative integer");
        }
      }
    } else if (key == "parallel") {
      plan.parallel = static_cast<int>(value.as_int());
      if (plan.parallel < 1) throw ConfigError(where(value) + ": parallel must be at least 1");
    } else {
      const std::string near = nearest_match(key, {"config", "set", "axes", "seeds", "parallel"});
      throw ConfigError(root.key_location(key).str() + ": sweep: unknown key '" + key + "'" +
                        (near.empty() ? std::string() : " (did you mean '" + near + "'?)"));
    }
  }
  return plan;
}

SweepAxis parse_sweep_axis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw ConfigError("--axis '" + text + "': expected key=value1,value2,... (e.g. optimizer=simplex,nlopt)");
  }
  SweepAxis axis{text.substr(0, eq), {}};
  std::string rest = text.substr(eq + 1);
  std::size_t start = 0;
  while (start <= rest.size()) {
    const auto comma = rest.find(',', start);
    const std::string value = rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (value.empty()) throw ConfigError("--axis '" + text + "': empty value");
    axis.values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return axis;
}

std::vector<SweepRunSpec> expand_sweep(const SweepPlan& plan) {
  std::set<std::string> keys;
  for (const SweepAxis& axis : plan.axes) {
    if (axis.key == "seed") throw ConfigError("sweep: do not sweep 'seed' as an axis; list the seeds under seeds:");
    if (axis.values.empty()) throw ConfigError("sweep: axis '" + axis.key + "' has no values");
    if (!keys.insert(axis.key).second) throw ConfigError("sweep: axis '" + axis.key + "' is given twice");
  }
  if (plan.seeds.empty()) throw ConfigError("sweep: no seeds");
  std::size_t combinations = 1;
  for (const SweepAxis& axis : plan.axes) combinations *= axis.values.size();
  std::vector<SweepRunSpec> runs;
  for (std::size_t c = 0; c < combinations; ++c) {
    std::vector<std::string> values(plan.axes.size());
    std::size_t rest = c;
    for (std::size_t a = plan.axes.size(); a-- > 0;) {
      values[a] = plan.axes[a].values[rest % plan.axes[a].values.size()];
      rest /= plan.axes[a].values.size();
    }
    for (std::uint64_t seed : plan.seeds) {
      SweepRunSpec run;
      run.index = runs.size();
      char name[32];
      std::snprintf(name, sizeof name, "run_%04zu", run.index);
      run.name = name;
      run.axis_values = values;
      run.seed = seed;
      run.overrides = plan.shared_overrides;
      for (std::size_t a = 0; a < plan.axes.size(); ++a) run.overrides.push_back(plan.axes[a].key + "=" + values[a]);
      run.overrides.push_back("seed=" + std::to_string(seed));
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

}  // namespace reconplan
