#pragma once
// An Optimizer that is a ViewScheduler driving a LocalSearchStrategy: the common body of the
// `simplex` and `nlopt` plugins, which only add their strategy and parameters.
#include <memory>
#include <utility>

#include "reconplan/optimize/optimizer.h"
#include "reconplan/optimize/view_scheduler.h"

namespace reconplan {

class ScheduledOptimizer : public Optimizer {
 public:
  ScheduledOptimizer(const ViewSchedulerOptions& options, std::shared_ptr<const LocalSearchStrategy> strategy)
      : scheduler_(options, std::move(strategy)) {}

  void setup(const OptimizationProblem& problem) override { scheduler_.setup(problem); }
  OptimizationResult solve(const Termination& termination) override { return scheduler_.solve(termination); }

  ViewScheduler& scheduler() { return scheduler_; }

 private:
  ViewScheduler scheduler_;
};

}  // namespace reconplan
