#include "reconplan/util/termination.h"

#include <unistd.h>

#include <cmath>
#include <csignal>

#include "reconplan/util/error.h"

namespace reconplan {

namespace {
// Lock-free, so setting it from a signal handler is async-signal-safe.
std::atomic<bool> g_cancel_requested{false};
std::atomic<int> g_cancel_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free);
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int signal_number) {
  if (g_cancel_requested.exchange(true)) {
    // The second signal: the user does not want to wait for the safe point.
    constexpr char message[] = "\nreconplan: second interrupt, stopping now (outputs of this run are incomplete)\n";
    [[maybe_unused]] const auto ignored = ::write(STDERR_FILENO, message, sizeof message - 1);
    ::_exit(128 + signal_number);
  }
  g_cancel_signal.store(signal_number);
  constexpr char message[] =
      "\nreconplan: interrupted, stopping at the next safe point (interrupt again to stop at once)\n";
  [[maybe_unused]] const auto ignored = ::write(STDERR_FILENO, message, sizeof message - 1);
}
}  // namespace

Interrupted::~Interrupted() = default;

Termination::Termination(double max_seconds) : max_seconds_(max_seconds) {
  if (std::isnan(max_seconds)) throw Error("Termination: the time limit is NaN (a programming error)");
}

bool Termination::should_stop() const { return cancel_requested() || elapsed_s() >= max_seconds_; }

double Termination::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Termination::request_cancel(int signal_number) {
  g_cancel_signal.store(signal_number, std::memory_order_relaxed);
  g_cancel_requested.store(true, std::memory_order_relaxed);
}

bool Termination::cancel_requested() { return g_cancel_requested.load(std::memory_order_relaxed); }

int Termination::cancel_signal() { return cancel_requested() ? g_cancel_signal.load(std::memory_order_relaxed) : 0; }

void Termination::install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

void Termination::throw_if_cancelled(const std::string& where) {
  if (!cancel_requested()) return;
  const int signal_number = cancel_signal() ? cancel_signal() : SIGINT;
  throw Interrupted(std::string("interrupted (") + (signal_number == SIGTERM ? "SIGTERM" : "SIGINT") + ") " + where,
                    signal_number);
}

}  // namespace reconplan
