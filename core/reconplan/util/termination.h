#pragma once
// An external termination condition (as OMPL's PlannerTerminationCondition): a wall-clock
// deadline and/or a cancel flag set by a signal handler.
//
// Interruption (Ctrl-C, `kill`): the first SIGINT or SIGTERM only sets the flag; long stages stop
// at their next safe point and the pipeline keeps what finished, marked partial. A second signal
// ends the process at once (exit 128 + signal), for a user who does not want to wait.
#include <atomic>
#include <chrono>
#include <limits>

#include "reconplan/util/error.h"

namespace reconplan {

class Termination {
 public:
  Termination() = default;
  explicit Termination(double max_seconds);
  bool should_stop() const;
  double elapsed_s() const;
  /// Requests every Termination to stop (the signal handler; tests).
  static void request_cancel(int signal_number = 2);
  static bool cancel_requested();
  /// The signal that requested the stop (SIGINT = 2, SIGTERM = 15), 0 if none.
  static int cancel_signal();
  /// Installs the SIGINT/SIGTERM handlers described above.
  static void install_signal_handlers();
  /// Throws Interrupted if a stop was requested: called at the pipeline's safe points.
  static void throw_if_cancelled(const std::string& where);

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double max_seconds_ = std::numeric_limits<double>::infinity();
};

/// The run was stopped by SIGINT/SIGTERM. exit_code(): 128 + the signal (130, 143).
class Interrupted : public Error {
 public:
  Interrupted(const std::string& what, int signal_number) : Error(what), signal_(signal_number) {}
  ~Interrupted() override;
  int exit_code() const { return 128 + signal_; }

 private:
  int signal_;
};

}  // namespace reconplan
