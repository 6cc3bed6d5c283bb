#pragma once
// An external termination condition (as OMPL's PlannerTerminationCondition): a wall-clock
// deadline and/or a cancel flag set by a signal handler.
#include <atomic>
#include <chrono>
#include <limits>

namespace reconplan {

class Termination {
 public:
  Termination() = default;
  explicit Termination(double max_seconds);
  bool should_stop() const;
  double elapsed_s() const;
  /// Requests every Termination to stop (Ctrl-C handler).
  static void request_cancel();
  static bool cancel_requested();

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double max_seconds_ = std::numeric_limits<double>::infinity();
};

}  // namespace reconplan
