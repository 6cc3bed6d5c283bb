#include "reconplan/optimize/simplex_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "reconplan/util/error.h"

namespace reconplan {

namespace {

/// A uniformly random rotation (normalised 4D Gaussian as a quaternion).
Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  if (q.norm() < 1e-12) q = Eigen::Quaterniond::Identity();
  q.normalize();
  return q.toRotationMatrix();
}

double single_cost(std::span<const CandidateCost> costs) {
  if (costs.size() != 1) throw Error("SimplexSearch::tell: expected exactly one cost");
  return costs[0].cost;
}

}  // namespace

SimplexSearch::SimplexSearch(const Vec3d& initial_position, const LocalSearchContext& context,
                             const SimplexSearchOptions& options, std::mt19937_64& rng)
    : context_(context), options_(options) {
  if (!(options_.initial_edge_m > 0.0) || !(options_.min_edge_m > 0.0) ||
      !(options_.max_edge_m > options_.min_edge_m) || options_.steps_per_round < 1) {
    throw Error("SimplexSearch: sizes must satisfy 0 < min_edge_m < max_edge_m, initial_edge_m > 0, steps >= 1");
  }
  create_around(initial_position, rng);
}

bool SimplexSearch::safe(const Vec3d& p) const {
  return p.allFinite() && (context_.airspace == nullptr || context_.airspace->is_safe(p));
}

void SimplexSearch::create_around(const Vec3d& centre, std::mt19937_64& rng) {
  // Regular tetrahedron with circumradius R = edge · sqrt(3/8), centred on the view.
  static const std::array<Vec3d, 4> unit = {Vec3d(1, 1, 1), Vec3d(1, -1, -1), Vec3d(-1, 1, -1), Vec3d(-1, -1, 1)};
  const double radius = options_.initial_edge_m * std::sqrt(3.0 / 8.0);
  // Prefer an orientation whose vertices are all inside the airspace (tight spaces), then pull
  // the remaining unsafe vertices towards the (safe) centre.
  int best_safe = -1;
  std::array<Vec3d, 4> best{};
  for (int attempt = 0; attempt < 8 && best_safe < 4; ++attempt) {
    const Eigen::Matrix3d r = random_rotation(rng);
    std::array<Vec3d, 4> cand;
    int n_safe = 0;
    for (int i = 0; i < 4; ++i) {
      cand[i] = centre + r * (unit[i] / std::sqrt(3.0)) * radius;
      n_safe += safe(cand[i]) ? 1 : 0;
    }
    if (n_safe > best_safe) { best_safe = n_safe; best = cand; }
  }
  // (A view hugging the boundary may need many halvings; the centre itself is safe.)
  for (Vec3d& p : best) {
    for (int halving = 0; halving < 40 && !safe(p); ++halving) p = centre + 0.5 * (p - centre);
    if (!safe(p)) p = centre;
  }
  v_ = best;
  f_.fill(std::numeric_limits<double>::infinity());
  phase_ = Phase::Done;
  all_infeasible_ = false;
}

double SimplexSearch::longest_edge() const {
  double e = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) e = std::max(e, (v_[i] - v_[j]).norm());
  return e;
}

bool SimplexSearch::needs_reset() const {
  const double e = longest_edge();
  return all_infeasible_ || !(e >= options_.min_edge_m) || e > options_.max_edge_m;
}

void SimplexSearch::begin_round(const Vec3d& current_position, std::mt19937_64& rng) {
  if (needs_reset()) {
    create_around(current_position, rng);
    ++resets_;
  }
  round_reach_ = reach_m(current_position);
  round_centre_ = current_position;
  steps_left_ = options_.steps_per_round;
  costs_valid_ = false;
  phase_ = Phase::Evaluate;  // the objective changed since the last round: re-evaluate first
}

void SimplexSearch::feed_known_costs() {
  while (phase_ != Phase::Done && phase_ != Phase::Evaluate) {
    CandidateCost known{std::numeric_limits<double>::infinity(), -1.0};
    if (within_reach(trial_)) {
      if (!speculation_valid_) return;
      const double c = speculative_cost_[worst_][static_cast<int>(phase_) - 1];
      if (std::isnan(c)) return;  // (not asked: cannot happen for the first step's trials)
      known.cost = c;
    }
    tell(std::span<const CandidateCost>(&known, 1));
  }
}

Vec3d SimplexSearch::trial_point(Phase kind, const Vec3d& hpc, const Vec3d& w) {
  switch (kind) {
    case Phase::Reflect: return hpc + (hpc - w);
    case Phase::Expand: return hpc + 2.0 * (hpc - w);
    case Phase::ContractOutside: return hpc + 0.5 * (hpc - w);
    case Phase::ContractInside: return hpc - 0.5 * (hpc - w);
    default: throw Error("SimplexSearch::trial_point: not a trial phase");
  }
}

Vec3d SimplexSearch::centroid_without(int worst) const {
  Vec3d sum = Vec3d::Zero();
  for (int i = 0; i < 4; ++i) {
    if (i != worst) sum += v_[i];
  }
  return sum / 3.0;
}

std::vector<Vec3d> SimplexSearch::evaluation_points() {
  std::vector<Vec3d> points(v_.begin(), v_.end());
  speculative_asked_.clear();
  const bool first_step = steps_left_ == options_.steps_per_round;
  if (!options_.speculative_trials || !first_step) return points;
  for (int w = 0; w < 4; ++w) {
    const Vec3d hpc = centroid_without(w);
    for (int k = 0; k < kTrialKinds; ++k) {
      const Phase kind = static_cast<Phase>(k + 1);
      const Vec3d p = trial_point(kind, hpc, v_[w]);
      if (!within_reach(p)) continue;                    // costs +inf without an evaluation
      if (kind == Phase::Expand && !safe(p)) continue;   // never evaluated: the reflection is kept
      points.push_back(p);
      speculative_asked_.push_back({w, k});
    }
  }
  return points;
}

void SimplexSearch::step_done() {
  speculation_valid_ = false;  // the speculative costs belong to the round's first vertex set
  --steps_left_;
  if (steps_left_ <= 0 || all_infeasible_) {
    phase_ = Phase::Done;
  } else if (costs_valid_) {
    start_step();
  } else {
    phase_ = Phase::Evaluate;  // after a shrink
  }
}

void SimplexSearch::start_step() {
  std::array<int, 4> order{0, 1, 2, 3};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return f_[a] < f_[b]; });
  best_ = order[0];
  lousy_ = order[2];
  worst_ = order[3];
  if (!std::isfinite(f_[best_])) {  // every vertex outside the airspace: start afresh next round
    all_infeasible_ = true;
    phase_ = Phase::Done;
    return;
  }
  hpc_ = centroid_without(worst_);
  refl_ = trial_point(Phase::Reflect, hpc_, v_[worst_]);
  trial_ = refl_;
  phase_ = Phase::Reflect;
  feed_known_costs();
}

std::vector<Vec3d> SimplexSearch::ask() {
  switch (phase_) {
    case Phase::Evaluate: return evaluation_points();
    case Phase::Reflect:
    case Phase::Expand:
    case Phase::ContractOutside:
    case Phase::ContractInside: return {trial_};
    case Phase::Done: return {};
  }
  return {};
}

void SimplexSearch::shrink() {
  for (int i = 0; i < 4; ++i) {
    if (i != best_) v_[i] = v_[best_] + 0.5 * (v_[i] - v_[best_]);
  }
  f_.fill(std::numeric_limits<double>::infinity());  // the shrunk vertices need new costs
  costs_valid_ = false;
}

void SimplexSearch::tell(std::span<const CandidateCost> costs) {
  auto accept = [&](const Vec3d& p, double f) {
    v_[worst_] = p;
    f_[worst_] = f;
    step_done();
  };
  switch (phase_) {
    case Phase::Evaluate: {
      if (costs.size() != 4 + speculative_asked_.size()) {
        throw Error("SimplexSearch::tell: expected " + std::to_string(4 + speculative_asked_.size()) + " costs");
      }
      for (int i = 0; i < 4; ++i) f_[i] = costs[i].cost;
      for (auto& row : speculative_cost_) row.fill(std::numeric_limits<double>::quiet_NaN());
      for (std::size_t k = 0; k < speculative_asked_.size(); ++k) {
        speculative_cost_[speculative_asked_[k][0]][speculative_asked_[k][1]] = costs[4 + k].cost;
      }
      speculation_valid_ = !speculative_asked_.empty();
      costs_valid_ = true;
      start_step();
      return;
    }
    case Phase::Reflect: {
      f_refl_ = single_cost(costs);
      if (f_refl_ < f_[best_]) {
        const Vec3d expanded = trial_point(Phase::Expand, hpc_, v_[worst_]);
        if (safe(expanded)) {
          trial_ = expanded;
          phase_ = Phase::Expand;
        } else {
          accept(refl_, f_refl_);  // expansion prohibited: it would leave the airspace
        }
      } else if (f_refl_ < f_[lousy_]) {
        accept(refl_, f_refl_);
      } else if (f_refl_ < f_[worst_]) {
        trial_ = trial_point(Phase::ContractOutside, hpc_, v_[worst_]);
        phase_ = Phase::ContractOutside;
      } else {
        trial_ = trial_point(Phase::ContractInside, hpc_, v_[worst_]);
        phase_ = Phase::ContractInside;
      }
      break;
    }
    case Phase::Expand: {
      const double fe = single_cost(costs);
      if (fe < f_refl_) accept(trial_, fe); else accept(refl_, f_refl_);
      break;
    }
    case Phase::ContractOutside: {
      const double fc = single_cost(costs);
      if (fc <= f_refl_) accept(trial_, fc); else { shrink(); step_done(); }
      break;
    }
    case Phase::ContractInside: {
      const double fc = single_cost(costs);
      if (fc < f_[worst_]) accept(trial_, fc); else { shrink(); step_done(); }
      break;
    }
    case Phase::Done: throw Error("SimplexSearch::tell called after the round ended");
  }
  feed_known_costs();
}

double SimplexSearch::reach_m(const Vec3d& current_position) const {
  // Every point of one step lies within 5ρ of the centroid c, ρ = the largest vertex distance
  // from c (the expansion hpc + 2(hpc − w) with |hpc − c| ≤ ρ, |hpc − w| ≤ 2ρ is the farthest).
  const double fresh = 5.0 * options_.initial_edge_m * std::sqrt(3.0 / 8.0);
  if (needs_reset()) return fresh;
  const Vec3d c = (v_[0] + v_[1] + v_[2] + v_[3]) / 4.0;
  double rho = 0.0;
  for (const Vec3d& p : v_) rho = std::max(rho, (p - c).norm());
  return (current_position - c).norm() + 5.0 * rho;
}

nlohmann::json SimplexSearch::state() const {
  return {{"longest_edge_m", longest_edge()}, {"resets", resets_}};
}

SimplexStrategy::SimplexStrategy(double initial_edge_fraction, double min_edge_fraction, double max_edge_fraction,
                                 int steps_per_round, Speculation speculation)
    : initial_edge_fraction_(initial_edge_fraction),
      min_edge_fraction_(min_edge_fraction),
      max_edge_fraction_(max_edge_fraction),
      steps_per_round_(steps_per_round),
      speculation_(speculation) {
  if (!(initial_edge_fraction > 0.0) || !(min_edge_fraction > 0.0) || !(max_edge_fraction > min_edge_fraction)) {
    throw ConfigError("simplex: simplex size fractions must satisfy 0 < min < max and initial > 0");
  }
  if (steps_per_round < 1) throw ConfigError("simplex: steps_per_round must be >= 1");
}

std::unique_ptr<ViewSearch> SimplexStrategy::create(const Vec3d& initial_position, const LocalSearchContext& context,
                                                    std::mt19937_64& rng) const {
  const double d = context.max_view_distance_m;
  SimplexSearchOptions o;
  o.initial_edge_m = initial_edge_fraction_ * d;
  o.min_edge_m = min_edge_fraction_ * d;
  o.max_edge_m = std::max(max_edge_fraction_ * d, 2.0 * o.initial_edge_m);
  o.steps_per_round = steps_per_round_;
  o.speculative_trials = speculation_ == Speculation::On || (speculation_ == Speculation::Auto && context.wide_batches);
  return std::make_unique<SimplexSearch>(initial_position, context, o, rng);
}

}  // namespace reconplan
