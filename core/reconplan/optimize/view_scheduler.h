#pragma once
// The view scheduler shared by the optimizer plugins (simplex, nlopt): paper §4.2 without the
// per-view position search, which a LocalSearchStrategy supplies.
//
// One round:
//   1. select a set of views: views are visited in a random order where views optimized less
//      often come first with higher probability (weighted sampling without replacement), and a
//      view joins the set if it is far enough from every view already in it. `exact`
//      independence: farther than 2·d_max plus both views' search reaches (their candidates then
//      see disjoint samples, so optimizing them together equals optimizing them one after the
//      other); `relaxed` independence: at least `relaxed_spacing_m` apart (default d_max / 2; the
//      original research code uses d_max), so that many more views share a round and a GPU gets
//      wide batches; two views of a set may then see samples in common, and their moves, each judged
//      with all other views in place, are made together (a Jacobi step; the next round
//      re-evaluates every vertex against the state the round left). `auto`: relaxed where the
//      backend prefers wide batches (cuda), exact elsewhere;
//   2. evaluate each view's current pose (exact orientation) and, phase by phase, all candidates
//      that the views' searches ask for, in ONE evaluate_candidates call per phase, with the
//      orientation searched at every candidate; every candidate names its view as the moving
//      view (CandidateQuery::moving_view), so it is judged against the state without that view
//      while all views stay active;
//   3. each view takes the best safe candidate if it beats its current pose (raw ΔO and penalised
//      cost), so every accepted move lowers O at the time it is accepted (under exact
//      independence); the views that move are moved to their new poses (Backend::move_views).
// One iteration = one view optimized. Termination: the summed gain of the rounds of the last
// `window` iterations (at least two rounds) between 0 and `threshold`·O, max iterations, max wall
// time, or the external Termination.
//
// Optional view count adaptation (beyond the paper, §6.6): periodically remove views whose
// removal raises O by less than `removal_threshold`, and, while the fraction of samples with
// h ≥ h_max is below `target_fraction` and fewer than `max_views` views exist, add the best of a
// batch of candidate views placed in front of deficient samples.
//
// The result depends only on the config and the seed, not on the thread count: the schedule is
// drawn from seed-derived streams, and each view's search gets its own stream per round.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "reconplan/config/parameters.h"
#include "reconplan/geometry/samples.h"
#include "reconplan/optimize/local_search.h"
#include "reconplan/optimize/optimizer.h"

namespace reconplan {

enum class Independence { Auto, Exact, Relaxed };
enum class ReevaluatedOrientation { Auto, Search, Keep };

struct ViewSchedulerOptions {
  std::uint64_t max_iterations = 0;     ///< views optimized; 0 = no limit
  double max_time_s = 0.0;              ///< wall time of solve(); 0 = no limit
  std::uint64_t convergence_window = 100;  ///< K: iterations over which the gain is summed
  double convergence_threshold = 1e-3;  ///< stop when gain(last K) < threshold · O
  double boundary_margin_m = 2.5;       ///< clearance below which candidates are penalised
  double boundary_penalty = 0.5;        ///< share of a candidate's gain lost at clearance 0
  std::uint64_t max_views_per_set = 0;  ///< 0 = as many as are independent
  Independence independence = Independence::Auto;
  double relaxed_spacing_m = 0.0;       ///< least distance within a relaxed set; 0 = d_max / 2
  /// Keep: points the view's previous round evaluated (the simplex vertices, asked again for
  /// their re-evaluation) keep the orientation found then instead of searching it again (their ΔO
  /// is still exact for that pose, at the cost of one frustum instead of a search). Search: the
  /// orientation is searched again. Auto: keep on backends that prefer wide batches (cuda).
  ReevaluatedOrientation reevaluated_orientation = ReevaluatedOrientation::Auto;
  double progress_interval_s = 5.0;     ///< progress line interval (non-terminal)
  // View count adaptation (§6.6).
  bool adapt_view_count = false;
  double target_fraction = 0.95;        ///< wanted fraction of samples with h ≥ h_max
  std::uint64_t max_views = 0;          ///< view budget; 0 = twice the initial count
  double removal_threshold = 1.0;       ///< a view is negligible if removing it raises O less
  std::uint64_t adapt_interval = 0;     ///< iterations between adaptations; 0 = the view count
  std::uint64_t add_candidates = 32;    ///< candidate views evaluated per addition batch
  double add_standoff_fraction = 0.5;   ///< candidate distance from a deficient sample, · d_max

  /// Throws ConfigError naming the field.
  void check() const;
};

/// Adds the scheduler's parameters (shared by every plugin using it) to a plugin schema.
void add_view_scheduler_parameters(ParameterSchema& schema);
ViewSchedulerOptions view_scheduler_options(const ParameterSet& params);

class ViewScheduler {
 public:
  ViewScheduler(ViewSchedulerOptions options, std::shared_ptr<const LocalSearchStrategy> strategy);

  /// Validates the problem (backend, airspace, d_max) and moves initial views that lie outside
  /// the airspace straight up to the nearest safe altitude (InputError if there is none).
  void setup(const OptimizationProblem& problem);
  OptimizationResult solve(const Termination& termination);

  /// Diagnostics of the last solve (tests): one record per round.
  struct RoundRecord {
    std::vector<std::uint32_t> set;     ///< the views optimized together
    std::vector<std::uint32_t> moved;   ///< those that took a new pose
    std::vector<ViewPose> new_poses;    ///< the poses they took (same order as moved)
    double objective_before = 0.0;      ///< O with every view active, before the round
    double objective_after = 0.0;       ///< O after the round
    double predicted_change = 0.0;      ///< Σ over moved views of ΔO(new pose) − ΔO(current pose)
  };
  void set_record_rounds(bool on) { record_rounds_ = on; }
  const std::vector<RoundRecord>& rounds() const { return rounds_; }

 private:
  /// A point a view's round asked for. The simplex vertices are asked again every round: their
  /// clearance (the airspace does not change) and, with kept orientations, their pose carry over.
  struct AskedPoint {
    Vec3d position;
    double clearance = 0.0;
    bool evaluated = false;  ///< `pose` holds the pose evaluated there (first evaluation of the round)
    ViewPose pose;
  };
  struct ViewState {
    std::unique_ptr<ViewSearch> search;
    std::vector<AskedPoint> known;  ///< the points of the view's last round
    std::uint64_t times_optimized = 0;
    bool removed = false;
  };
  std::vector<std::uint32_t> select_independent_set(std::uint64_t round);
  /// The least distance between two views of a set, or a negative value for exact independence.
  double relaxed_spacing() const;
  /// Whether re-evaluated points keep their orientation (the option with `auto` resolved).
  bool keeps_known_orientations() const;
  /// Returns the decrease of O (≥ 0).
  double optimize_set(const std::vector<std::uint32_t>& set, std::uint64_t round);
  /// Returns the change of the view count (adds and removes).
  /// Returns how many views were added and removed.
  std::size_t adapt_view_count(std::uint64_t adaptation, nlohmann::json& log);
  std::vector<Vec3d> addition_candidates(std::mt19937_64& rng, std::size_t count) const;
  double penalised(double delta, double clearance) const;
  void create_search(std::uint32_t id, std::uint64_t salt);
  std::size_t num_alive() const;

  ViewSchedulerOptions options_;
  std::shared_ptr<const LocalSearchStrategy> strategy_;
  OptimizationProblem problem_;
  bool ready_ = false;
  std::vector<ViewState> views_;
  std::uint64_t evaluations_ = 0;
  /// Wall time of the solve by activity (details["time_s"]): where a latency-bound run goes.
  struct Times {
    double select = 0, search = 0, evaluate = 0, move = 0, record = 0;
  } times_;
  bool record_rounds_ = false;
  std::vector<RoundRecord> rounds_;
};

}  // namespace reconplan
