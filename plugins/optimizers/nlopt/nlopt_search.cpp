#include "nlopt_search.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <nlopt.hpp>

#include "reconplan/util/error.h"

namespace reconplan {

namespace {

// LN_PRAXIS is left out on purpose: it draws from NLopt's global random generator, which would
// make results depend on the thread schedule.
const std::vector<std::pair<std::string, nlopt::algorithm>>& algorithm_table() {
  static const std::vector<std::pair<std::string, nlopt::algorithm>> table = {
      {"LN_SBPLX", nlopt::LN_SBPLX},       {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD},
      {"LN_BOBYQA", nlopt::LN_BOBYQA},     {"LN_COBYLA", nlopt::LN_COBYLA},
      {"LN_NEWUOA_BOUND", nlopt::LN_NEWUOA_BOUND}};
  return table;
}

nlopt::algorithm algorithm_by_name(const std::string& name) {
  for (const auto& [n, a] : algorithm_table()) if (n == name) return a;
  check_nlopt_algorithm(name);  // throws
  return nlopt::LN_SBPLX;
}

struct ObjectiveData {
  const CallbackSearch::Evaluate* evaluate;
  double reference = 0.0;  ///< magnitude of the first finite cost (scale of the outside penalty)
  bool has_reference = false;
  double worst = 0.0;      ///< the largest finite cost seen (outside points must be worse)
  double step = 1.0;
};

double objective(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  auto* d = static_cast<ObjectiveData*>(data);
  const CandidateCost c = (*d->evaluate)(Vec3d(x[0], x[1], x[2]));
  if (std::isfinite(c.cost)) {
    if (!d->has_reference) { d->reference = std::abs(c.cost); d->has_reference = true; d->worst = c.cost; }
    d->worst = std::max(d->worst, c.cost);
    return c.cost;
  }
  // Outside the airspace: worse than every safe point seen, rising with the depth outside so that
  // model-based algorithms are pushed back in.
  const double depth = std::isfinite(c.clearance) ? std::abs(c.clearance) : 1e6;
  return std::max(d->worst, 0.0) + std::max(1.0, d->reference) * (0.1 + depth / d->step);
}

}  // namespace

const std::vector<std::string>& nlopt_algorithm_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& entry : algorithm_table()) n.push_back(entry.first);
    return n;
  }();
  return names;
}

void check_nlopt_algorithm(const std::string& name) {
  const auto& names = nlopt_algorithm_names();
  if (std::find(names.begin(), names.end(), name) != names.end()) return;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw ConfigError("optimizer 'nlopt': unknown algorithm '" + name + "'; choose one of: " + list);
}

NloptSearch::NloptSearch(const LocalSearchContext& context, const NloptSearchOptions& options)
    : context_(context), options_(options), step_(options.initial_step_m) {
  check_nlopt_algorithm(options_.algorithm);
  if (options_.evaluations_per_round < 1) throw ConfigError("optimizer 'nlopt': evaluations_per_round must be >= 1");
  if (!(options_.initial_step_m > 0) || !(options_.min_step_m > 0) || !(options_.max_step_m >= options_.initial_step_m)) {
    throw ConfigError("optimizer 'nlopt': steps must satisfy 0 < min_step_m, 0 < initial_step_m <= max_step_m");
  }
}

NloptSearch::~NloptSearch() { stop_worker(); }

double NloptSearch::reach_m(const Vec3d&) const {
  return std::sqrt(3.0) * options_.trust_factor * step_;  // half-diagonal of the round's box
}

void NloptSearch::round_finished(const Vec3d&, bool moved) {
  step_ = moved ? std::min(step_ * 1.5, options_.max_step_m) : step_ * 0.5;
  if (step_ < options_.min_step_m) step_ = options_.initial_step_m;  // the objective keeps changing
}

nlohmann::json NloptSearch::state() const { return {{"step_m", step_}, {"algorithm", options_.algorithm}}; }

void NloptSearch::run_round(const Vec3d& start, std::mt19937_64&, const Evaluate& evaluate) {
  nlopt::opt opt(algorithm_by_name(options_.algorithm), 3);
  const double half = options_.trust_factor * step_;
  std::vector<double> lb(3), ub(3), x(3), steps(3, step_);
  for (int k = 0; k < 3; ++k) {
    lb[k] = start[k] - half;
    ub[k] = start[k] + half;
    if (context_.airspace) {
      const Box3d box = context_.airspace->bounds();
      lb[k] = std::max(lb[k], box.min()[k]);
      ub[k] = std::min(ub[k], box.max()[k]);
    }
    x[k] = std::clamp(start[k], lb[k], ub[k]);
    if (!(ub[k] > lb[k])) { lb[k] = x[k] - 1e-9; ub[k] = x[k] + 1e-9; }
  }
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_initial_step(steps);
  opt.set_maxeval(options_.evaluations_per_round);
  opt.set_xtol_abs(options_.min_step_m * 0.1);
  ObjectiveData data{&evaluate, 0.0, false, step_};
  opt.set_min_objective(objective, &data);
  double f = 0.0;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    // An expected outcome of a flat objective: the round simply ends.
  }
}

NloptStrategy::NloptStrategy(std::string algorithm, int evaluations_per_round, double initial_step_fraction,
                             double trust_factor)
    : algorithm_(std::move(algorithm)),
      evaluations_per_round_(evaluations_per_round),
      initial_step_fraction_(initial_step_fraction),
      trust_factor_(trust_factor) {
  check_nlopt_algorithm(algorithm_);
  if (evaluations_per_round_ < 1) throw ConfigError("optimizer 'nlopt': evaluations_per_round must be >= 1");
  if (!(initial_step_fraction_ > 0)) throw ConfigError("optimizer 'nlopt': step_fraction must be > 0");
}

std::unique_ptr<ViewSearch> NloptStrategy::create(const Vec3d&, const LocalSearchContext& context,
                                                  std::mt19937_64&) const {
  NloptSearchOptions o;
  o.algorithm = algorithm_;
  o.evaluations_per_round = evaluations_per_round_;
  o.initial_step_m = initial_step_fraction_ * context.max_view_distance_m;
  o.min_step_m = 0.02 * o.initial_step_m;
  o.max_step_m = 2.0 * o.initial_step_m;  // larger boxes would cost independence (reach)
  o.trust_factor = trust_factor_;
  return std::make_unique<NloptSearch>(context, o);
}

}  // namespace reconplan
