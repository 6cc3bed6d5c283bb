#pragma once
// Host side of a pairwise heuristic: the CPU entry points of the Heuristic interface, looping over
// batches with TBB and calling the heuristic's RECONPLAN_HD pair function through the shared loops
// of heuristic_loops.h. A plugin derives from PairHeuristic<ItsPair>, sets pair_ and max_distance_
// in setup(), and (where built with nvcc) overrides the device entry points with its own kernels.
//
// Also: the "reach" parameters every distance-weighted heuristic shares (d_max given directly, or
// derived from a target ground sample distance and the camera).
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "reconplan/camera/camera.h"
#include "reconplan/config/option_schema.h"
#include "reconplan/config/parameters.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/engine/heuristic_loops.h"
#include "reconplan/util/error.h"
#include "reconplan/util/termination.h"

namespace reconplan {

template <class Pair>
class PairHeuristic : public Heuristic {
 public:
  double max_distance_m() const override {
    require_setup();
    return max_distance_;
  }

  float pair_contribution(const ObservationRay& a, const ObservationRay& b) const override {
    require_setup();
    return pair_(a, b);
  }

  void sample_values(const ObservationListsView& lists, std::span<const std::uint32_t> samples,
                     std::span<float> h_out) const override {
    require_setup();
    const std::size_t n = samples.empty() ? lists.num_samples : samples.size();
    if (h_out.size() != n) {
      throw Error("Heuristic::sample_values: output has " + std::to_string(h_out.size()) + " entries, expected " +
                  std::to_string(n));
    }
    const Pair pair = pair_;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const tbb::blocked_range<std::size_t>& r) {
      // Quadratic in the views per sample: with many views (a city's initial network) this runs
      // for minutes. After Ctrl-C the values are left unfinished; the caller's next safe point
      // (Termination::throw_if_cancelled) discards them.
      if (Termination::cancel_requested()) return;
      for (std::size_t k = r.begin(); k < r.end(); ++k) {
        const std::uint32_t s = samples.empty() ? static_cast<std::uint32_t>(k) : samples[k];
        h_out[k] = list_value(lists.rays + lists.offset[s], lists.count[s], pair);
      }
    });
  }

  void ray_gains(const ObservationListsView& lists, std::span<const RayGainQuery> queries,
                 std::span<float> gain_out) const override {
    require_setup();
    if (gain_out.size() != queries.size()) {
      throw Error("Heuristic::ray_gains: output has " + std::to_string(gain_out.size()) + " entries, expected " +
                  std::to_string(queries.size()));
    }
    const Pair pair = pair_;
    auto body = [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        const RayGainQuery& q = queries[k];
        gain_out[k] = ray_gain(lists.rays + lists.offset[q.sample], lists.count[q.sample], q.ray, pair);
      }
    };
    // Small batches (one candidate's samples inside an already parallel loop) run inline.
    if (queries.size() < 4096) {
      body(0, queries.size());
    } else {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, queries.size(), 1024),
                        [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
    }
  }

  /// The pair function (valid after setup()); used by device entry points and tests.
  const Pair& pair_function() const {
    require_setup();
    return pair_;
  }

 protected:
  void require_setup() const {
    if (!ready_) throw Error("heuristic used before setup(camera) was called (a caller bug)");
  }
  void set_pair(const Pair& pair, double max_distance_m) {
    pair_ = pair;
    max_distance_ = max_distance_m;
    ready_ = true;
  }

 private:
  Pair pair_{};
  double max_distance_ = 0.0;
  bool ready_ = false;
};

/// The reach every distance-weighted heuristic shares: d_max given directly, or derived from a
/// target ground sample distance and the camera. A heuristic's options derive from it.
struct ReachOptions {
  double max_distance_m = 50.0;  ///< d_max of w2 (Eq. 4); 0: from target_gsd_m
  double target_gsd_m = 0.0;     ///< used only if max_distance_m is 0
};

inline const OptionSchema<ReachOptions>& reach_option_schema() {
  static const OptionSchema<ReachOptions> schema = [] {
    OptionSchema<ReachOptions> s;
    s.field("max_distance_m", &ReachOptions::max_distance_m).min(0.0).with_unit("m")
        .describe("d_max of w2 (Eq. 4): views farther away contribute nothing; 0 derives it from target_gsd_m");
    s.field("target_gsd_m", &ReachOptions::target_gsd_m).min(0.0).with_unit("m")
        .describe("target ground sample distance; used only if max_distance_m is 0: d_max = distance of that GSD");
    return s;
  }();
  return schema;
}

/// Declares `max_distance_m` and `target_gsd_m` in a heuristic's schema.
inline void add_reach_parameters(ParameterSchema& schema) {
  for (const ParamSpec& spec : reach_option_schema().schema().specs()) schema.append(spec);
}

/// d_max from the bound parameters and the camera. Throws ConfigError (via params.fail) if neither
/// is given.
inline double resolve_max_distance(const ParameterSet& params, const Camera& camera) {
  const ReachOptions reach = reach_option_schema().read(params);
  if (reach.max_distance_m > 0.0) return reach.max_distance_m;
  if (reach.target_gsd_m <= 0.0) {
    params.fail("max_distance_m", "max_distance_m is 0 and target_gsd_m is 0: set one of them (e.g. max_distance_m: 50)");
  }
  return camera.distance_for_gsd(reach.target_gsd_m);
}

}  // namespace reconplan
