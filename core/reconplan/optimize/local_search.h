#pragma once
// The "local position optimizer" strategy that the ViewScheduler drives, one object per view.
//
// The scheduler optimizes sets of mutually independent views together and evaluates all of their
// candidate positions in one batched Backend::evaluate_candidates call per phase (so a GPU
// backend gets large batches). A strategy therefore does not call the backend itself: it is an
// ask/tell state machine. Per round (one optimization of the view):
//
//   begin_round(current position)
//   loop: points = ask()   // the positions it wants evaluated next; empty: the round is over
//         tell(costs)      // one cost per point, in the same order
//
// Costs are ΔO (lower is better) with the airspace boundary penalty applied, +inf for positions
// outside the airspace (never sent to the backend). The scheduler itself remembers every
// evaluated candidate and decides which pose the view takes (a strategy only steers the search).
#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/airspace/airspace.h"
#include "reconplan/geometry/types.h"

namespace reconplan {

/// What a strategy may know about the problem.
struct LocalSearchContext {
  const Airspace* airspace = nullptr;
  double max_view_distance_m = 0.0;  ///< d_max of the heuristic (scale of a view's reach)
  /// The backend evaluates wide batches of candidates about as fast as narrow ones (a GPU):
  /// a strategy may then ask for more points at once to save backend calls.
  bool wide_batches = false;
};

/// The cost of one asked position.
struct CandidateCost {
  double cost = 0.0;       ///< penalised ΔO, +inf outside the airspace
  double clearance = 0.0;  ///< Airspace::clearance of the position (≤ 0 outside)
};

/// The per-view search state, kept across rounds.
class ViewSearch {
 public:
  virtual ~ViewSearch() = default;
  /// Starts a round from the view's current position. `rng` is this view's stream for this
  /// round (derived from seed, view id and round, so results do not depend on scheduling).
  virtual void begin_round(const Vec3d& current_position, std::mt19937_64& rng) = 0;
  /// Positions to evaluate next; empty once the round is over.
  virtual std::vector<Vec3d> ask() = 0;
  /// Costs of the positions of the last ask(), in order.
  virtual void tell(std::span<const CandidateCost> costs) = 0;
  /// An upper bound on the distance between `current_position` and any position the next round
  /// (begun there) may ask for. The scheduler uses it for the independence test.
  virtual double reach_m(const Vec3d& current_position) const = 0;
  /// Called after the round with the pose position the scheduler chose (may differ from every
  /// point the strategy would pick, e.g. when no candidate beat the current pose).
  virtual void round_finished(const Vec3d& /*chosen_position*/, bool /*moved*/) {}
  /// Free-form state for diagnostics (e.g. simplex size).
  virtual nlohmann::json state() const { return nlohmann::json::object(); }
};

class LocalSearchStrategy {
 public:
  virtual ~LocalSearchStrategy() = default;
  /// A fresh search for a view starting at `initial_position`; `rng` is the view's creation
  /// stream (random initial simplex orientation and the like).
  virtual std::unique_ptr<ViewSearch> create(const Vec3d& initial_position, const LocalSearchContext& context,
                                             std::mt19937_64& rng) const = 0;
  virtual std::string name() const = 0;
  /// Whether ViewSearch objects of this strategy use worker threads (callback-driven libraries).
  virtual bool uses_threads() const { return false; }
};

}  // namespace reconplan
