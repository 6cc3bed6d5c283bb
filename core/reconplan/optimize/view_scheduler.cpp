#include "reconplan/optimize/view_scheduler.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <sstream>

#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include "reconplan/airspace/placement.h"
#include "reconplan/optimize/rng_streams.h"
#include "reconplan/util/error.h"
#include "reconplan/util/progress.h"

namespace reconplan {

namespace {

// True if the backend holds exactly `views` as its ids 0..n-1, all active: the state a fresh
// set_views(views) would build (the pipeline set them for the initial network's figures), so a
// second one would only recompute it (most of a minute per 0.1 km² of city on the CPU).
bool holds_exactly(const Backend& backend, std::span<const ViewPose> views) {
  if (backend.num_views() != views.size()) return false;
  for (std::uint32_t id = 0; id < views.size(); ++id) {
    if (!backend.is_active(id)) return false;
    const ViewPose held = backend.view(id);
    if (held.position != views[id].position || held.yaw_deg != views[id].yaw_deg || held.pitch_deg != views[id].pitch_deg)
      return false;
  }
  return true;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

/// O is a running sum over many samples: after thousands of incremental updates a backend that
/// sums in floating point carries rounding noise (the cpu backend's O of a fully covered town ends
/// at ~1e-10, not 0). Gains within this share of the initial O count as zero when judging
/// convergence; without it such a run chases noise until its time limit.
constexpr double kObjectiveNoiseShare = 1e-9;

/// Adds the wall time of its scope to `sink` (seconds).
class ScopedTimer {
 public:
  explicit ScopedTimer(double& sink) : sink_(sink), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { sink_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& sink_;
  std::chrono::steady_clock::time_point start_;
};

/// Runs a backend call inside the strategy's timed scope, charging its time to `sink` instead.
template <class Call>
void charge_backend_call(double& sink, double& strategy, Call&& call) {
  const double before = sink;
  {
    ScopedTimer timer(sink);
    call();
  }
  strategy -= sink - before;
}

std::string format_status(const ProgressFigures& f, double views_per_s, std::size_t set_size, std::size_t views) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "O=%.1f |U|=%zu h>=h_max=%.1f%% views=%zu set=%zu %.2f views/s", f.objective,
                f.num_unseen, 100.0 * f.fraction_h_ge_hmax, views, set_size, views_per_s);
  return buf;
}

/// The entry of `points` at exactly `position`, if any.
template <class Point>
Point* find_point(std::vector<Point>& points, const Vec3d& position) {
  const auto it = std::find_if(points.begin(), points.end(), [&](const Point& p) { return p.position == position; });
  return it != points.end() ? &*it : nullptr;
}

/// Moves p straight up (then down) to the first safe altitude within the airspace bounds.
bool lift_into_airspace(const Airspace& airspace, Vec3d& p) {
  if (airspace.is_safe(p)) return true;
  const Box3d box = airspace.bounds();
  const double step = 0.5;
  for (double z = std::max(p.z(), box.min().z()); z <= box.max().z(); z += step) {
    const Vec3d q(p.x(), p.y(), z);
    if (safe_for_placement(airspace, q)) { p = q; return true; }
  }
  for (double z = std::min(p.z(), box.max().z()); z >= box.min().z(); z -= step) {
    const Vec3d q(p.x(), p.y(), z);
    if (safe_for_placement(airspace, q)) { p = q; return true; }
  }
  return false;
}

}  // namespace

ViewScheduler::ViewScheduler(ViewSchedulerOptions options, std::shared_ptr<const LocalSearchStrategy> strategy)
    : options_(options), strategy_(std::move(strategy)) {
  options_.check();
  if (!strategy_) throw Error("ViewScheduler: no local search strategy given");
}

void ViewScheduler::setup(const OptimizationProblem& problem) {
  if (!problem.backend) throw Error("optimizer: setup() needs a backend");
  if (!problem.airspace) throw Error("optimizer: setup() needs an airspace");
  if (!(problem.max_view_distance_m > 0.0) || !std::isfinite(problem.max_view_distance_m)) {
    throw Error("optimizer: max_view_distance_m (the heuristic's d_max) must be a positive number, got " +
                std::to_string(problem.max_view_distance_m));
  }
  if (problem.initial_views.empty()) throw InputError("optimizer: the initial camera network has no views");
  problem_ = problem;
  std::size_t lifted = 0;
  for (std::size_t i = 0; i < problem_.initial_views.size(); ++i) {
    ViewPose& v = problem_.initial_views[i];
    if (problem_.airspace->is_safe(v.position)) continue;  // the initial network kept its margin (placement.h)
    const Vec3d before = v.position;
    if (!lift_into_airspace(*problem_.airspace, v.position)) {
      std::ostringstream s;
      s << "optimizer: initial view " << i << " at (" << before.x() << ", " << before.y() << ", " << before.z()
        << ") lies outside the airspace (" << problem_.airspace->description()
        << ") and no safe altitude exists above or below it; check the initial network and the airspace section";
      throw InputError(s.str());
    }
    ++lifted;
  }
  if (lifted > 0) {
    spdlog::warn("optimizer: {} of {} initial views lay outside the airspace and were moved vertically into it",
                 lifted, problem_.initial_views.size());
  }
  if (!holds_exactly(*problem_.backend, problem_.initial_views)) problem_.backend->set_views(problem_.initial_views);
  views_.clear();
  views_.resize(problem_.initial_views.size());
  for (std::uint32_t id = 0; id < views_.size(); ++id) create_search(id, 0);
  rounds_.clear();
  evaluations_ = 0;
  ready_ = true;
}

void ViewScheduler::create_search(std::uint32_t id, std::uint64_t salt) {
  LocalSearchContext context{problem_.airspace, problem_.max_view_distance_m, problem_.backend->specs().prefers_wide_batches};
  auto rng = derive_stream(problem_.seed, StreamPurpose::ViewCreation, id, salt);
  views_[id].search = strategy_->create(problem_.backend->view(id).position, context, rng);
}

std::size_t ViewScheduler::num_alive() const {
  return static_cast<std::size_t>(std::count_if(views_.begin(), views_.end(), [](const ViewState& v) { return !v.removed; }));
}

double ViewScheduler::penalised(double delta, double clearance) const {
  if (!(clearance > 0.0)) return kInf;
  if (options_.boundary_margin_m <= 0.0 || clearance >= options_.boundary_margin_m) return delta;
  const double p = options_.boundary_penalty * (1.0 - clearance / options_.boundary_margin_m);
  // Near the boundary a gain shrinks and a loss grows: the search is steered away from it.
  return delta < 0.0 ? delta * (1.0 - p) : delta * (1.0 + p);
}

std::vector<std::uint32_t> ViewScheduler::select_independent_set(std::uint64_t round) {
  auto rng = derive_stream(problem_.seed, StreamPurpose::SetSelection, round);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::uint64_t max_count = 0;
  for (const ViewState& v : views_) if (!v.removed) max_count = std::max(max_count, v.times_optimized);
  // Weighted random order without replacement (Efraimidis-Spirakis keys log(u)/w): views that were
  // optimized less often than others get a larger weight and tend to come first.
  std::vector<std::pair<double, std::uint32_t>> keyed;
  keyed.reserve(views_.size());
  for (std::uint32_t id = 0; id < views_.size(); ++id) {
    const double u = uniform(rng);  // drawn for every view (also removed ones): stream stays aligned
    if (views_[id].removed) continue;
    const double w = 1.0 + static_cast<double>(max_count - views_[id].times_optimized);
    keyed.emplace_back(std::log(std::max(u, 1e-300)) / w, id);
  }
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  const double independence = 2.0 * problem_.max_view_distance_m;
  const double spacing = relaxed_spacing();
  std::vector<std::uint32_t> set;
  std::vector<Vec3d> positions;
  std::vector<double> reaches;
  for (const auto& [key, id] : keyed) {
    const Vec3d p = problem_.backend->view(id).position;
    const double r = spacing < 0.0 ? views_[id].search->reach_m(p) : 0.0;
    bool independent = true;
    for (std::size_t k = 0; k < set.size() && independent; ++k) {
      const double d = (p - positions[k]).norm();
      independent = spacing < 0.0 ? d > independence + r + reaches[k] : d >= spacing;
    }
    if (!independent) continue;
    set.push_back(id);
    positions.push_back(p);
    reaches.push_back(r);
    if (options_.max_views_per_set > 0 && set.size() >= options_.max_views_per_set) break;
  }
  std::sort(set.begin(), set.end());
  return set;
}

double ViewScheduler::relaxed_spacing() const {
  const bool relaxed = options_.independence == Independence::Relaxed ||
                       (options_.independence == Independence::Auto && problem_.backend->specs().prefers_wide_batches);
  if (!relaxed) return -1.0;
  return options_.relaxed_spacing_m > 0.0 ? options_.relaxed_spacing_m : 0.5 * problem_.max_view_distance_m;
}

bool ViewScheduler::keeps_known_orientations() const {
  return options_.reevaluated_orientation == ReevaluatedOrientation::Keep ||
         (options_.reevaluated_orientation == ReevaluatedOrientation::Auto && problem_.backend->specs().prefers_wide_batches);
}

double ViewScheduler::optimize_set(const std::vector<std::uint32_t>& set, std::uint64_t round) {
  Backend& backend = *problem_.backend;
  const bool keep_known = keeps_known_orientations();
  const Airspace& airspace = *problem_.airspace;
  const double objective_before = backend.objective();

  struct Slot {
    std::uint32_t id;
    ViewPose current;
    double current_delta = 0.0;
    double current_cost = 0.0;
    bool has_best = false;
    ViewPose best;
    double best_delta = 0.0;
    double best_cost = kInf;
    bool running = true;
    double current_clearance = 0.0;
    std::vector<Vec3d> asked;
    std::vector<CandidateCost> costs;
    std::vector<std::ptrdiff_t> query_of;  ///< index into the batch, -1 if outside the airspace
    std::vector<AskedPoint> points;        ///< this round's asked points (the view's next `known`)
  };
  std::vector<Slot> slots(set.size());
  for (std::size_t k = 0; k < set.size(); ++k) {
    slots[k].id = set[k];
    slots[k].current = backend.view(set[k]);
  }
  ScopedTimer search_timer(times_.search);  // everything below but the backend calls (subtracted)
  // The views' searches are independent (own state, own random stream) and the airspace is
  // read-only, so their host work (simplex steps, clearance of every asked point: ~2 ms a round
  // for 30 views, as much as a GPU evaluation) runs in parallel. Strategies that drive worker
  // threads of their own stay serial.
  const bool parallel = !strategy_->uses_threads();
  auto for_each_slot = [&](auto&& fn) {
    if (!parallel) {
      for (Slot& s : slots) fn(s);
      return;
    }
    tbb::parallel_for(std::size_t{0}, slots.size(), [&](std::size_t k) { fn(slots[k]); });
  };
  // The clearance of p, measured once: from this round's or the view's last round's points where
  // it was asked before; p joins this round's points.
  auto clearance_of = [&](Slot& s, const Vec3d& p) {
    if (!p.allFinite()) return 0.0;
    if (const AskedPoint* now = find_point(s.points, p)) return now->clearance;
    const AskedPoint* before = find_point(views_[s.id].known, p);
    AskedPoint& point = s.points.emplace_back();
    point.position = p;
    point.clearance = before ? before->clearance : airspace.clearance(p);
    return point.clearance;
  };
  // A slot's next points and their clearance.
  auto ask_next = [&](Slot& s) {
    s.asked.clear();
    if (!s.running) return;
    s.asked = views_[s.id].search->ask();
    if (s.asked.empty()) { s.running = false; return; }
    s.costs.assign(s.asked.size(), CandidateCost{});
    for (std::size_t i = 0; i < s.asked.size(); ++i) {
      s.costs[i].clearance = clearance_of(s, s.asked[i]);
    }
  };
  std::vector<CandidateResult> results;
  // The costs of a slot's points (its best move so far updated), told to its search.
  auto tell_results = [&](Slot& s) {
    if (s.asked.empty()) return;
    for (std::size_t i = 0; i < s.asked.size(); ++i) {
      if (s.query_of[i] < 0) { s.costs[i].cost = kInf; continue; }
      const CandidateResult& r = results[static_cast<std::size_t>(s.query_of[i])];
      const double cost = penalised(r.delta_objective, s.costs[i].clearance);
      s.costs[i].cost = cost;
      if (keep_known) {
        AskedPoint* point = find_point(s.points, s.asked[i]);  // (recorded by clearance_of)
        if (!point->evaluated) {
          point->evaluated = true;
          point->pose = r.pose;
          point->pose.position = s.asked[i];
        }
      }
      if (r.delta_objective < s.current_delta && cost < s.current_cost && cost < s.best_cost) {
        s.has_best = true;
        s.best = r.pose;
        s.best.position = s.asked[i];
        s.best_delta = r.delta_objective;
        s.best_cost = cost;
      }
    }
    views_[s.id].search->tell(s.costs);
  };
  // Parallel regions wake the worker threads: each does as much as it can (a tell and the next
  // ask together), so that a round has one region per phase.
  for_each_slot([&](Slot& s) {
    auto rng = derive_stream(problem_.seed, StreamPurpose::ViewRound, s.id, round);
    views_[s.id].search->begin_round(s.current.position, rng);
    s.current_clearance = clearance_of(s, s.current.position);
    ask_next(s);
  });

  std::vector<CandidateQuery> queries;
  for (bool first_phase = true;; first_phase = false) {
    queries.clear();
    if (first_phase) {
      // The current poses, exactly as they are: the reference every move must beat.
      for (const Slot& s : slots) {
        CandidateQuery q;
        q.position = s.current.position;
        q.search_orientation = false;
        q.yaw_deg = s.current.yaw_deg;
        q.pitch_deg = s.current.pitch_deg;
        q.moving_view = s.id;
        queries.push_back(q);
      }
    }
    bool any_asked = false;
    for (Slot& s : slots) {  // the batch, in slot order (the same for any thread count)
      s.query_of.clear();
      if (s.asked.empty()) continue;
      any_asked = true;
      for (std::size_t i = 0; i < s.asked.size(); ++i) {
        if (s.costs[i].clearance > 0.0) {
          s.query_of.push_back(static_cast<std::ptrdiff_t>(queries.size()));
          CandidateQuery q;
          q.position = s.asked[i];
          q.search_orientation = true;
          q.moving_view = s.id;  // judged against every other view in place
          const AskedPoint* known = keep_known ? find_point(views_[s.id].known, s.asked[i]) : nullptr;
          if (known && known->evaluated) {
            q.search_orientation = false;
            q.yaw_deg = known->pose.yaw_deg;
            q.pitch_deg = known->pose.pitch_deg;
          }
          queries.push_back(q);
        } else {
          s.query_of.push_back(-1);
        }
      }
    }
    if (!first_phase && !any_asked) break;
    results.assign(queries.size(), CandidateResult{});
    if (!queries.empty()) {
      charge_backend_call(times_.evaluate, times_.search,
                          [&] { backend.evaluate_candidates(queries, results); });  // ONE batched call per phase
      evaluations_ += queries.size();
    }
    if (first_phase) {
      for (std::size_t k = 0; k < slots.size(); ++k) {
        slots[k].current_delta = results[k].delta_objective;
        // The current pose is safe (it was accepted or lifted in); its penalty still counts so
        // that a view near the boundary is encouraged to leave it.
        slots[k].current_cost = penalised(results[k].delta_objective, std::max(slots[k].current_clearance, 1e-12));
      }
    }
    if (!any_asked) break;  // (first phase without asks: only the current poses were needed)
    for_each_slot([&](Slot& s) {
      tell_results(s);
      ask_next(s);
    });
  }

  RoundRecord record;
  record.set = set;
  record.objective_before = objective_before;
  for (Slot& s : slots) {
    views_[s.id].known = std::move(s.points);
    views_[s.id].search->round_finished((s.has_best ? s.best : s.current).position, s.has_best);
    ++views_[s.id].times_optimized;
    if (s.has_best) {
      record.moved.push_back(s.id);
      record.new_poses.push_back(s.best);
      record.predicted_change += s.best_delta - s.current_delta;
    }
  }
  if (!record.moved.empty()) {  // only views that move change the state
    charge_backend_call(times_.move, times_.search, [&] { backend.move_views(record.moved, record.new_poses); });
  }
  const double objective_after = backend.objective();
  if (record_rounds_) {
    record.objective_after = objective_after;
    rounds_.push_back(std::move(record));
  }
  return objective_before - objective_after;
}

std::vector<Vec3d> ViewScheduler::addition_candidates(std::mt19937_64& rng, std::size_t count) const {
  const Airspace& airspace = *problem_.airspace;
  std::vector<Vec3d> out;
  const SampleSet* samples = problem_.samples;
  const std::vector<float> h = problem_.backend->sample_values();
  if (samples && samples->size() == h.size() && !h.empty()) {
    // The samples below h_max are the lowest (1 − fraction_h_ge_hmax) share of h.
    const EngineFigures f = problem_.backend->figures();
    const std::size_t deficient_count =
        std::min(h.size(), static_cast<std::size_t>(std::llround((1.0 - f.fraction_h_ge_hmax) * h.size())));
    if (deficient_count == 0) return out;
    std::vector<std::uint32_t> order(h.size());
    std::iota(order.begin(), order.end(), 0u);
    std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(deficient_count - 1), order.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return h[a] != h[b] ? h[a] < h[b] : a < b; });
    order.resize(deficient_count);
    std::sort(order.begin(), order.end());
    std::uniform_int_distribution<std::size_t> pick(0, order.size() - 1);
    const double standoff = options_.add_standoff_fraction * problem_.max_view_distance_m;
    const double factors[] = {1.0, 0.75, 1.25, 0.5, 1.5};
    for (std::size_t tries = 0; out.size() < count && tries < 8 * count; ++tries) {
      const std::uint32_t s = order[pick(rng)];
      const Vec3d p = samples->positions[s].cast<double>();
      const Vec3d n = samples->normals[s].cast<double>();
      for (double f2 : factors) {
        Vec3d c = p + n * (standoff * f2);
        if (airspace.is_safe(c)) { out.push_back(c); break; }
      }
    }
    return out;
  }
  const Box3d box = airspace.bounds();
  std::uniform_real_distribution<double> ux(box.min().x(), box.max().x()), uy(box.min().y(), box.max().y()),
      uz(box.min().z(), box.max().z());
  for (std::size_t tries = 0; out.size() < count && tries < 50 * count; ++tries) {
    Vec3d c(ux(rng), uy(rng), uz(rng));
    if (airspace.is_safe(c)) out.push_back(c);
  }
  return out;
}

std::size_t ViewScheduler::adapt_view_count(std::uint64_t adaptation, nlohmann::json& log) {
  Backend& backend = *problem_.backend;
  auto rng = derive_stream(problem_.seed, StreamPurpose::Adaptation, adaptation);
  std::size_t removed = 0, added = 0;

  // Removal: cheapest views first, each re-checked against the state the previous removals left.
  std::vector<std::pair<double, std::uint32_t>> deltas;
  for (std::uint32_t id = 0; id < views_.size(); ++id) {
    if (!views_[id].removed) deltas.emplace_back(backend.removal_delta(id), id);
  }
  std::sort(deltas.begin(), deltas.end());
  for (const auto& [first_delta, id] : deltas) {
    if (first_delta >= options_.removal_threshold) break;
    if (num_alive() <= 1) break;
    if (backend.removal_delta(id) >= options_.removal_threshold) continue;
    const std::uint32_t ids[] = {id};
    backend.deactivate_views(ids);
    views_[id].removed = true;
    ++removed;
  }

  // Addition: one batch of candidates in front of deficient samples; the best mutually
  // independent ones (so their gains add up exactly) are added.
  const std::uint64_t budget = options_.max_views > 0 ? options_.max_views : 2 * problem_.initial_views.size();
  EngineFigures f = backend.figures();
  if (f.fraction_h_ge_hmax < options_.target_fraction && num_alive() < budget) {
    const std::vector<Vec3d> positions = addition_candidates(rng, options_.add_candidates);
    std::vector<CandidateQuery> queries(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) queries[i].position = positions[i];
    std::vector<CandidateResult> results(queries.size());
    if (!queries.empty()) {
      backend.evaluate_candidates(queries, results);
      evaluations_ += queries.size();
    }
    std::vector<std::size_t> order(results.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return results[a].delta_objective != results[b].delta_objective
                 ? results[a].delta_objective < results[b].delta_objective
                 : a < b;
    });
    std::vector<Vec3d> chosen;
    std::uint64_t min_count = std::numeric_limits<std::uint64_t>::max();
    for (const ViewState& v : views_) if (!v.removed) min_count = std::min(min_count, v.times_optimized);
    for (std::size_t i : order) {
      if (num_alive() >= budget) break;
      if (!(results[i].delta_objective < -options_.removal_threshold)) break;  // a meaningful gain
      const bool independent = std::all_of(chosen.begin(), chosen.end(), [&](const Vec3d& c) {
        return (c - positions[i]).norm() > 2.0 * problem_.max_view_distance_m;
      });
      if (!independent) continue;
      ViewPose pose = results[i].pose;
      pose.position = positions[i];
      const std::uint32_t id = backend.add_view(pose);
      if (id >= views_.size()) views_.resize(id + 1);
      views_[id].removed = false;
      views_[id].times_optimized = min_count == std::numeric_limits<std::uint64_t>::max() ? 0 : min_count;
      create_search(id, adaptation + 1);
      chosen.push_back(positions[i]);
      ++added;
    }
  }
  f = backend.figures();
  log.push_back({{"adaptation", adaptation}, {"removed", removed}, {"added", added}, {"views", num_alive()},
                 {"objective", f.objective}, {"fraction_h_ge_hmax", f.fraction_h_ge_hmax}});
  if (removed + added > 0) {
    spdlog::info("optimizer: adaptation {}: removed {} and added {} views, {} views, {:.1f}% of samples at h_max",
                 adaptation, removed, added, num_alive(), 100.0 * f.fraction_h_ge_hmax);
  }
  return removed + added;
}

OptimizationResult ViewScheduler::solve(const Termination& termination) {
  if (!ready_) throw Error("optimizer: solve() called before setup()");
  Backend& backend = *problem_.backend;
  const Termination own_deadline = options_.max_time_s > 0 ? Termination(options_.max_time_s) : Termination();
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  OptimizationResult result;
  result.details["initial"] = to_json(backend.figures());
  ProgressFigures figures = backend.progress();
  result.details["strategy"] = strategy_->name();
  times_ = Times{};
  auto record = [&](std::uint64_t iteration) {
    ScopedTimer timer(times_.record);
    figures = backend.progress();
    result.history.push_back(IterationRecord{iteration, elapsed(), figures.objective, figures.num_unseen,
                                             figures.fraction_h_ge_hmax});
  };
  record(0);

  const std::size_t initial_count = views_.size();
  const std::uint64_t record_every = std::max<std::uint64_t>(1, initial_count / 20);
  const std::uint64_t adapt_every = options_.adapt_interval > 0 ? options_.adapt_interval : std::max<std::uint64_t>(1, initial_count);
  Progress progress("optimize", options_.max_iterations, options_.progress_interval_s);

  std::uint64_t iteration = 0, round = 0, adaptation = 0, next_record = record_every, next_adapt = adapt_every;
  std::uint64_t window_start = 0;  // convergence is judged only over iterations after this
  const double noise_floor = kObjectiveNoiseShare * std::abs(backend.objective());
  std::deque<std::pair<std::uint64_t, double>> gains;  // (iteration after the round, gain)
  double window_gain = 0.0;
  std::size_t set_size_sum = 0;
  nlohmann::json adaptations = nlohmann::json::array();
  std::string reason;

  while (true) {
    if (Termination::cancel_requested()) { reason = "cancelled"; break; }
    if (termination.should_stop() || own_deadline.should_stop()) { reason = "time_limit"; break; }
    if (options_.max_iterations > 0 && iteration >= options_.max_iterations) { reason = "max_iterations"; break; }
    std::vector<std::uint32_t> set;
    {
      ScopedTimer timer(times_.select);
      set = select_independent_set(round);
    }
    if (set.empty()) { reason = "no_views"; break; }
    const double gain = optimize_set(set, round);
    ++round;
    iteration += set.size();
    set_size_sum += set.size();
    gains.emplace_back(iteration, gain);
    window_gain += gain;
    while (gains.size() > 2 && gains.front().first + options_.convergence_window <= iteration) {
      window_gain -= gains.front().second;
      gains.pop_front();
    }
    if (iteration >= next_record) {
      record(iteration);
      next_record = iteration + record_every;
      const double t = elapsed();
      progress.update(iteration, format_status(figures, t > 0 ? iteration / t : 0.0, set.size(), num_alive()));
    }
    if (options_.adapt_view_count && iteration >= next_adapt) {
      if (adapt_view_count(adaptation++, adaptations) > 0) {
        window_start = iteration;
        gains.clear();
        window_gain = 0.0;
      }
      next_adapt = iteration + adapt_every;
    }
    // The window holds at least two rounds (with wide relaxed sets one round can exceed K
    // iterations), and a window over which O rose (beyond rounding noise) is not converged:
    // relaxed rounds move views together and may overshoot, and the following rounds repair it.
    if (iteration - window_start >= options_.convergence_window && gains.size() >= 2 &&
        window_gain >= -noise_floor &&
        window_gain <= std::max(options_.convergence_threshold * std::abs(backend.objective()), noise_floor)) {
      // Converged; an adaptation that still changes the view count restarts the window.
      if (options_.adapt_view_count && adapt_view_count(adaptation++, adaptations) > 0) {
        window_start = iteration;
        gains.clear();
        window_gain = 0.0;
        next_adapt = iteration + adapt_every;
        continue;
      }
      reason = "converged";
      break;
    }
  }
  if (result.history.empty() || result.history.back().iteration != iteration) record(iteration);
  // The counter shows where the run ended: a run that converged (or was stopped) before
  // max_iterations does not claim to have run them all.
  progress.update(iteration);
  const std::string ended = reason == "max_iterations" ? std::string()
                            : reason == "converged"    ? "converged at iteration " + std::to_string(iteration) + ", "
                                                       : reason + " at iteration " + std::to_string(iteration) + ", ";
  progress.finish(ended + format_status(figures, elapsed() > 0 ? iteration / elapsed() : 0.0, 0, num_alive()),
                  reason == "max_iterations");

  for (std::uint32_t id = 0; id < views_.size(); ++id) {
    if (!views_[id].removed) result.views.push_back(backend.view(id));
  }
  result.iterations = iteration;
  result.candidate_evaluations = evaluations_;
  result.termination_reason = reason;
  result.details["final"] = to_json(backend.figures());
  result.details["rounds"] = round;
  result.details["mean_set_size"] = round > 0 ? static_cast<double>(set_size_sum) / round : 0.0;
  result.details["wall_time_s"] = elapsed();
  result.details["views_per_second"] = elapsed() > 0 ? iteration / elapsed() : 0.0;
  result.details["independence"] = relaxed_spacing() < 0.0 ? "exact" : "relaxed";
  result.details["reevaluated_orientation"] = keeps_known_orientations() ? "keep" : "search";
  if (relaxed_spacing() >= 0.0) result.details["relaxed_spacing_m"] = relaxed_spacing();
  result.details["time_s"] = {{"select_sets", times_.select},       {"strategy_and_airspace", times_.search},
                              {"evaluate_candidates", times_.evaluate}, {"move_views", times_.move},
                              {"figures", times_.record}};
  if (options_.adapt_view_count) {
    result.details["adaptations"] = adaptations;
    result.details["initial_view_count"] = initial_count;
    result.details["final_view_count"] = result.views.size();
  }
  spdlog::info("optimizer ({}): {} after {} iterations in {} rounds, {:.1f} s, O {:.1f} -> {:.1f}",
               strategy_->name(), reason, iteration, round, elapsed(),
               result.history.front().objective, figures.objective);
  return result;
}

}  // namespace reconplan
