#pragma once
// Adapter from a callback-driven optimizer library (NLopt: optimize() calls the objective and
// returns when done) to the scheduler's ask/tell protocol.
//
// Design: each round of a view runs the library on a worker thread. The objective callback
// publishes its point and blocks; ask() returns that point to the scheduler, which evaluates it
// together with the points of every other view of the set in one batched backend call, and
// tell() hands the cost back and wakes the worker. A sequential algorithm asks for one point at a
// time, so every phase batches exactly one candidate per running view, and the schedule (which
// points are evaluated in which batch) is independent of thread timing: results are
// deterministic. Running the library per round with a small evaluation budget, instead of once
// per view for the whole optimization, is what the changing objective demands anyway (the
// library's internal model would be stale after other views moved).
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <random>
#include <thread>

#include "reconplan/optimize/local_search.h"

namespace reconplan {

class CallbackSearch : public ViewSearch {
 public:
  using Evaluate = std::function<CandidateCost(const Vec3d&)>;

  CallbackSearch() = default;
  CallbackSearch(const CallbackSearch&) = delete;
  CallbackSearch& operator=(const CallbackSearch&) = delete;
  /// Stops a worker that is still running (evaluate() then throws RoundAborted inside it).
  ~CallbackSearch() override;

  void begin_round(const Vec3d& current_position, std::mt19937_64& rng) final;
  std::vector<Vec3d> ask() final;
  void tell(std::span<const CandidateCost> costs) final;

  /// Thrown by evaluate() when the search is destroyed mid-round.
  struct RoundAborted : std::exception {
    const char* what() const noexcept override { return "round aborted"; }
  };

 protected:
  /// One round on the worker thread: call `evaluate` for every objective value needed, return
  /// when done. Exceptions other than RoundAborted are rethrown from ask().
  virtual void run_round(const Vec3d& start, std::mt19937_64& rng, const Evaluate& evaluate) = 0;
  /// Stops the worker; derived destructors must call it before their members go away.
  void stop_worker();

 private:
  CandidateCost evaluate_blocking(const Vec3d& p);

  enum class State { Idle, Running, Asking, Answered, Finished };
  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable cv_;
  State state_ = State::Idle;
  bool abort_ = false;
  Vec3d point_ = Vec3d::Zero();
  CandidateCost answer_{};
  std::exception_ptr error_;
  std::mt19937_64 rng_;
};

}  // namespace reconplan
