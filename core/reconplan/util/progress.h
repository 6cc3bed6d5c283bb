#pragma once
// Progress for long stages: a redrawn bar when stderr is a terminal, plain periodic log lines
// otherwise (CI logs, pipes).
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace reconplan {

class Progress {
 public:
  /// total = 0: unknown (only a counter is shown).
  Progress(std::string label, std::uint64_t total, double line_interval_s = 5.0);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Thread safe. `status` is shown after the counter, e.g. "O=1234 |U|=12".
  void update(std::uint64_t done, const std::string& status = {});
  /// The final line. `complete`: the work is done (the counter shows the total); false for a run
  /// stopped early (time limit, interruption), whose counter stays where it is.
  void finish(const std::string& status = {}, bool complete = true);
  /// finish() where a line was already shown (the work took longer than one line interval), else
  /// nothing: for work that is quick on most inputs and long only on city-size ones.
  void finish_if_shown(const std::string& status = {});

 private:
  void draw(bool final_line);
  std::string label_;
  std::uint64_t total_;
  std::uint64_t done_ = 0;
  std::string status_;
  double line_interval_s_;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mutex_;
};

}  // namespace reconplan
