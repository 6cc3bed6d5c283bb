#pragma once
// The argument checks every backend makes before deactivate_views / activate_views /
// evaluate_candidates do any work, written once so that all backends reject the same calls with
// the same messages.
#include <algorithm>
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "reconplan/engine/backend.h"
#include "reconplan/util/error.h"

namespace reconplan {

/// Throws Error "<backend> backend: <what>: ..." if an id does not exist or a view is not in the
/// state the call needs (active for deactivation, inactive for activation), or is named twice.
template <class IsActive>
void check_view_transition(const char* backend, const char* what, std::span<const std::uint32_t> ids,
                           std::size_t num_views, bool must_be_active, IsActive&& is_active) {
  const std::string prefix = std::string(backend) + " backend: " + what + ": ";
  for (std::uint32_t id : ids) {
    if (id >= num_views) {
      throw Error(prefix + "view id " + std::to_string(id) + " does not exist (" + std::to_string(num_views) + " views)");
    }
    if (is_active(id) != must_be_active) {
      throw Error(prefix + "view " + std::to_string(id) + (must_be_active ? " is not active" : " is already active"));
    }
  }
  std::vector<std::uint32_t> sorted(ids.begin(), ids.end());
  std::sort(sorted.begin(), sorted.end());
  const auto repeated = std::adjacent_find(sorted.begin(), sorted.end());
  if (repeated != sorted.end()) throw Error(prefix + "view " + std::to_string(*repeated) + " is named twice");
}

/// Throws Error if activate_views or move_views (`what`) got a different number of poses than ids.
inline void check_pose_count(const char* backend, const char* what, std::size_t num_ids, std::size_t num_poses) {
  if (num_ids != num_poses) {
    throw Error(std::string(backend) + " backend: " + what + ": " + std::to_string(num_ids) + " ids but " +
                std::to_string(num_poses) + " poses");
  }
}

/// Throws Error if evaluate_candidates got a different number of results than queries, a query
/// with a non-finite position or orientation, or a moving view that is not an active view.
template <class IsActive>
void check_candidate_queries(const char* backend, std::span<const CandidateQuery> queries, std::size_t num_results,
                             std::size_t num_views, IsActive&& is_active) {
  const std::string prefix = std::string(backend) + " backend: evaluate_candidates: ";
  if (queries.size() != num_results) {
    throw Error(prefix + std::to_string(queries.size()) + " queries but " + std::to_string(num_results) + " results");
  }
  for (const auto& q : queries) {
    if (!q.position.allFinite() || !std::isfinite(q.yaw_deg) || !std::isfinite(q.pitch_deg)) {
      throw Error(prefix + "a candidate has a non-finite position or orientation");
    }
    if (q.moving_view != kNoView && (q.moving_view >= num_views || !is_active(q.moving_view))) {
      throw Error(prefix + "a candidate's moving view " + std::to_string(q.moving_view) +
                  " is not an active view (" + std::to_string(num_views) + " views)");
    }
  }
}

}  // namespace reconplan
