#pragma once
// Runs named pipeline stages: logs their start and end, times them, and records the seconds and
// each stage's results in the run summary.
#include <chrono>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace reconplan {

class StageTimer {
 public:
  explicit StageTimer(nlohmann::json& summary) : summary_(summary) {}

  /// Runs `body` as stage `name`; its returned JSON (may be null) becomes summary["results"][name].
  void run(const std::string& name, const std::function<nlohmann::json()>& body);
  /// Records that a stage was skipped and why (logged and put in summary["skipped"]).
  void skip(const std::string& name, const std::string& reason);
  double total_seconds() const;

 private:
  nlohmann::json& summary_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace reconplan
