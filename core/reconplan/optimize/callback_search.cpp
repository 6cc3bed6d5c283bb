#include "reconplan/optimize/callback_search.h"

#include "reconplan/util/error.h"

namespace reconplan {

CallbackSearch::~CallbackSearch() { stop_worker(); }

void CallbackSearch::stop_worker() {
  {
    std::lock_guard lock(mutex_);
    abort_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  std::lock_guard lock(mutex_);
  abort_ = false;
  state_ = State::Idle;
}

void CallbackSearch::begin_round(const Vec3d& current_position, std::mt19937_64& rng) {
  if (worker_.joinable()) stop_worker();  // a previous round that was never drained
  {
    std::lock_guard lock(mutex_);
    state_ = State::Running;
    error_ = nullptr;
    rng_ = rng;
  }
  worker_ = std::thread([this, start = current_position] {
    try {
      run_round(start, rng_, [this](const Vec3d& p) { return evaluate_blocking(p); });
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!abort_) error_ = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      state_ = State::Finished;
    }
    cv_.notify_all();
  });
}

CandidateCost CallbackSearch::evaluate_blocking(const Vec3d& p) {
  std::unique_lock lock(mutex_);
  if (abort_) throw RoundAborted();
  point_ = p;
  state_ = State::Asking;
  cv_.notify_all();
  cv_.wait(lock, [this] { return state_ == State::Answered || abort_; });
  if (abort_) throw RoundAborted();
  state_ = State::Running;
  return answer_;
}

std::vector<Vec3d> CallbackSearch::ask() {
  std::unique_lock lock(mutex_);
  if (state_ == State::Idle) return {};
  cv_.wait(lock, [this] { return state_ == State::Asking || state_ == State::Finished; });
  if (state_ == State::Asking) return {point_};
  lock.unlock();
  if (worker_.joinable()) worker_.join();
  lock.lock();
  state_ = State::Idle;
  if (error_) {
    auto e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
  return {};
}

void CallbackSearch::tell(std::span<const CandidateCost> costs) {
  {
    std::lock_guard lock(mutex_);
    if (state_ != State::Asking || costs.size() != 1) {
      throw Error("CallbackSearch::tell: expected exactly one cost for the asked point");
    }
    answer_ = costs[0];
    state_ = State::Answered;
  }
  cv_.notify_all();
}

}  // namespace reconplan
