#pragma once
// Collision-free legs through the airspace with OMPL. A multi-query roadmap planner (PRM,
// PRMstar, LazyPRM, LazyPRMstar) keeps ONE roadmap for all blocked legs: each query adds its two
// end points, grows the roadmap only while no path is found, and is cleared afterwards while the
// roadmap stays. Single-query planners (RRTConnect, RRTstar, BITstar, ...) are run once per
// blocked leg. States are checked with Airspace::is_safe, motions with Airspace::is_segment_safe.
// Found paths are shortened by skipping vertices wherever a straight segment is safe.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "reconplan/airspace/airspace.h"

namespace reconplan {

class LegPlanner {
 public:
  /// Throws ConfigError for an unknown planner name (listing the known ones).
  LegPlanner(const Airspace& airspace, const std::string& planner, double query_time_s, std::uint64_t seed);
  ~LegPlanner();
  LegPlanner(const LegPlanner&) = delete;
  LegPlanner& operator=(const LegPlanner&) = delete;

  /// A safe polyline a → b, or nothing if none was found within the query time.
  std::optional<std::vector<Vec3d>> plan(const Vec3d& a, const Vec3d& b);

  static const std::vector<std::string>& planner_names();
  static bool is_roadmap_planner(const std::string& name);

  std::size_t queries() const { return queries_; }
  std::size_t failures() const { return failures_; }
  /// Vertices of the shared roadmap (0 for single-query planners).
  std::size_t roadmap_vertices() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t queries_ = 0, failures_ = 0;
};

}  // namespace reconplan
