#pragma once
// Per-view downhill simplex over the 3D position (paper §4.2), as an ask/tell ViewSearch.
//
// The simplex starts as a randomly oriented regular tetrahedron around the initial view. Every
// round performs ONE Nelder-Mead step: the four vertices are re-evaluated first (the objective
// changes while other views move), then reflection, and expansion or an outside/inside
// contraction, or a shrink towards the best vertex. An expansion is prohibited where the expanded
// vertex would leave the airspace (the reflection is kept instead); vertices outside the airspace
// cost +inf, so the simplex contracts away from the boundary. Because the objective keeps
// changing, a simplex that has collapsed (or grown beyond d_max) is re-created around the view's
// current position with the initial size. Optionally a round performs several steps.
//
// Speculative trials (for backends that want wide batches, i.e. GPUs): the first step's trial
// points depend only on which vertex turns out worst, so a round can ask for the four vertices
// together with the reflection, expansion and both contractions for each of the four possible
// worst vertices (up to 20 points) in ONE batch, and then run the step from those costs. The
// simplex takes exactly the same steps as without speculation (tested); a round costs one
// backend call instead of three, for about three times the evaluations.
#include <array>
#include <cstdint>
#include <memory>
#include <random>

#include "reconplan/optimize/local_search.h"

namespace reconplan {

struct SimplexSearchOptions {
  double initial_edge_m = 5.0;  ///< edge of the initial regular tetrahedron
  double min_edge_m = 0.1;      ///< a simplex whose longest edge falls below this is re-created
  double max_edge_m = 50.0;     ///< ... or whose longest edge grows beyond this
  /// Nelder-Mead steps per round. The paper does one (after re-evaluating the vertices); more
  /// steps reuse the vertex costs of the same round (the objective only changes between rounds)
  /// and so cost fewer evaluations per step. Every point of a round stays within the one-step
  /// reach (points beyond it count as infeasible), so the independence test stays exact.
  int steps_per_round = 1;
  /// Ask the first step's possible trial points together with the vertices (see above).
  bool speculative_trials = false;
};

class SimplexSearch final : public ViewSearch {
 public:
  /// `context.airspace` may be null (unbounded space: analytic tests).
  SimplexSearch(const Vec3d& initial_position, const LocalSearchContext& context, const SimplexSearchOptions& options,
                std::mt19937_64& rng);

  void begin_round(const Vec3d& current_position, std::mt19937_64& rng) override;
  std::vector<Vec3d> ask() override;
  void tell(std::span<const CandidateCost> costs) override;
  double reach_m(const Vec3d& current_position) const override;
  nlohmann::json state() const override;

  const std::array<Vec3d, 4>& vertices() const { return v_; }
  double longest_edge() const;
  /// Number of times the simplex was re-created after a collapse or blow-up.
  std::uint64_t resets() const { return resets_; }

 private:
  enum class Phase { Evaluate, Reflect, Expand, ContractOutside, ContractInside, Done };
  static constexpr int kTrialKinds = 4;  ///< Reflect .. ContractInside
  /// The trial point of `kind` for centroid `hpc` of the other vertices and the worst vertex `w`.
  static Vec3d trial_point(Phase kind, const Vec3d& hpc, const Vec3d& w);
  /// Centroid of all vertices but `worst`, summed in index order (the same bits whichever the
  /// order of their costs, so speculative and asked trial points coincide exactly).
  Vec3d centroid_without(int worst) const;
  bool within_reach(const Vec3d& p) const { return (p - round_centre_).norm() <= round_reach_; }
  /// The Evaluate phase's points: the vertices, then the speculative trials (if any).
  std::vector<Vec3d> evaluation_points();
  void create_around(const Vec3d& centre, std::mt19937_64& rng);
  bool needs_reset() const;
  bool safe(const Vec3d& p) const;
  void shrink();
  /// Feeds the state machine the costs it already knows (+inf for trial points beyond the
  /// round's reach, speculative costs) until a point needs an evaluation or the round is over.
  void feed_known_costs();
  void step_done();
  /// Starts the next step from the current vertex costs (sorting, reflection).
  void start_step();

  LocalSearchContext context_;
  SimplexSearchOptions options_;
  std::array<Vec3d, 4> v_;
  std::array<double, 4> f_{};
  Phase phase_ = Phase::Done;
  int best_ = 0, lousy_ = 0, worst_ = 0;
  Vec3d hpc_ = Vec3d::Zero();   ///< centroid of all vertices but the worst
  Vec3d trial_ = Vec3d::Zero(); ///< the point asked in the current phase
  Vec3d refl_ = Vec3d::Zero();
  double f_refl_ = 0.0;
  bool all_infeasible_ = false;
  bool costs_valid_ = false;    ///< f_ holds this round's costs of v_
  int steps_left_ = 0;
  Vec3d round_centre_ = Vec3d::Zero();
  double round_reach_ = 0.0;
  std::uint64_t resets_ = 0;
  /// Speculative costs of this round's first step: [worst vertex][trial kind], NaN = not asked.
  std::array<std::array<double, kTrialKinds>, 4> speculative_cost_{};
  std::vector<std::array<int, 2>> speculative_asked_;  ///< (worst, kind) of each trial asked
  bool speculation_valid_ = false;
};

class SimplexStrategy final : public LocalSearchStrategy {
 public:
  /// Sizes as fractions of d_max (the context's max_view_distance_m).
  /// Speculative trials: Off, On, or Auto (on where the backend prefers wide batches,
  /// LocalSearchContext::wide_batches).
  enum class Speculation { Off, On, Auto };
  SimplexStrategy(double initial_edge_fraction, double min_edge_fraction = 0.002, double max_edge_fraction = 1.0,
                  int steps_per_round = 1, Speculation speculation = Speculation::Off);
  std::unique_ptr<ViewSearch> create(const Vec3d& initial_position, const LocalSearchContext& context,
                                     std::mt19937_64& rng) const override;
  std::string name() const override { return "simplex"; }

 private:
  double initial_edge_fraction_, min_edge_fraction_, max_edge_fraction_;
  int steps_per_round_;
  Speculation speculation_;
};

}  // namespace reconplan
