#include "reconplan/util/termination.h"

#include <cmath>

#include "reconplan/util/error.h"

namespace reconplan {

namespace {
// Lock-free, so setting it from a signal handler is async-signal-safe.
std::atomic<bool> g_cancel_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free);
}  // namespace

Termination::Termination(double max_seconds) : max_seconds_(max_seconds) {
  if (std::isnan(max_seconds)) throw Error("Termination: the time limit is NaN (a programming error)");
}

bool Termination::should_stop() const { return cancel_requested() || elapsed_s() >= max_seconds_; }

double Termination::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Termination::request_cancel() { g_cancel_requested.store(true, std::memory_order_relaxed); }

bool Termination::cancel_requested() { return g_cancel_requested.load(std::memory_order_relaxed); }

}  // namespace reconplan
