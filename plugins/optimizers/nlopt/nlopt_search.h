#pragma once
// Per-view position search with an NLopt derivative-free local algorithm, as a CallbackSearch:
// each round runs the algorithm on a worker thread with a small evaluation budget inside a box
// around the view (the "trust box", clipped to the airspace bounds), the objective callback
// evaluating each point through the scheduler's batched backend calls. The box half-width follows
// the view's step size, which grows after a round that moved the view and shrinks otherwise.
// Points outside the airspace get a finite penalty growing with their depth outside (NLopt's
// models need finite values); they are never evaluated by the backend nor accepted.
#include <string>
#include <vector>

#include "reconplan/optimize/callback_search.h"

namespace reconplan {

/// The NLopt algorithms offered (local, derivative-free, deterministic).
const std::vector<std::string>& nlopt_algorithm_names();
/// Throws ConfigError listing nlopt_algorithm_names() if `name` is not one of them.
void check_nlopt_algorithm(const std::string& name);

struct NloptSearchOptions {
  std::string algorithm = "LN_SBPLX";
  int evaluations_per_round = 6;  ///< NLopt maxeval of one round
  double initial_step_m = 5.0;    ///< initial step of the algorithm
  double min_step_m = 0.1;        ///< below this the step is reset to initial_step_m
  double max_step_m = 25.0;
  double trust_factor = 2.0;      ///< half-width of a round's box = trust_factor · step
};

class NloptSearch final : public CallbackSearch {
 public:
  NloptSearch(const LocalSearchContext& context, const NloptSearchOptions& options);
  ~NloptSearch() override;

  double reach_m(const Vec3d& current_position) const override;
  void round_finished(const Vec3d& chosen_position, bool moved) override;
  nlohmann::json state() const override;
  double step_m() const { return step_; }

 protected:
  void run_round(const Vec3d& start, std::mt19937_64& rng, const Evaluate& evaluate) override;

 private:
  LocalSearchContext context_;
  NloptSearchOptions options_;
  double step_;
};

class NloptStrategy final : public LocalSearchStrategy {
 public:
  /// Steps are fractions of d_max; throws ConfigError for an unknown algorithm.
  NloptStrategy(std::string algorithm, int evaluations_per_round, double initial_step_fraction,
                double trust_factor = 2.0);
  std::unique_ptr<ViewSearch> create(const Vec3d& initial_position, const LocalSearchContext& context,
                                     std::mt19937_64& rng) const override;
  std::string name() const override { return "nlopt:" + algorithm_; }
  bool uses_threads() const override { return true; }

 private:
  std::string algorithm_;
  int evaluations_per_round_;
  double initial_step_fraction_;
  double trust_factor_;
};

}  // namespace reconplan
