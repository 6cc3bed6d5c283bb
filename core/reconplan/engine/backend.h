#pragma once
// The backend plugin kind: the reconstructability engine (paper §4.2-4.3). It owns the proxy BVH,
// visibility, per-sample observation lists, h(s), the objective O and its changes, and the
// orientation search with spherical histograms. The API is batched ("evaluate these K candidate
// positions") so that a GPU backend can fill the device.
//
// State: a set of views with stable ids. Each view is either active (its observation rays are in
// the lists) or inactive. To move a view the optimizer deactivates it, evaluates candidates
// against the remaining views and activates it at the chosen pose (paper Fig. 5).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/camera/camera.h"
#include "reconplan/camera/view_pose.h"
#include "reconplan/engine/objective.h"
#include "reconplan/geometry/mesh.h"
#include "reconplan/geometry/samples.h"

namespace reconplan {

class Heuristic;

/// Settings shared by every backend (the `engine` config section).
struct EngineOptions {
  ObjectiveParams objective;             ///< h_max, λ
  double fov_margin_deg = 1.0;           ///< FOV reduction for visibility during planning (§4.3)
  double min_pitch_deg = -90.0;          ///< gimbal range for the orientation search
  double max_pitch_deg = 0.0;
  int histogram_subdivisions = 3;        ///< icosahedron subdivisions of the spherical histogram
  double orientation_resolution_deg = 2.5;  ///< final orientation grid (§4.3)
  double max_observation_angle_deg = 85.0;  ///< a sample faces a camera if the angle is below this
  int threads = 0;                       ///< 0 = all hardware threads (CPU work)
};

/// Everything a backend needs; the pointed-to data outlives the backend.
struct EngineScene {
  const TriangleMesh* proxy = nullptr;   ///< occluders for visibility
  const SampleSet* samples = nullptr;    ///< the samples on the proxy
  Camera camera;
  std::shared_ptr<const Heuristic> heuristic;
  EngineOptions options;
};

/// A candidate camera position (and, unless the orientation is searched, its orientation).
/// No view: a candidate that is evaluated as a view added to the active ones.
inline constexpr std::uint32_t kNoView = 0xFFFFFFFFu;

struct CandidateQuery {
  Vec3d position = Vec3d::Zero();
  bool search_orientation = true;  ///< false: evaluate exactly `yaw_deg`, `pitch_deg`
  double yaw_deg = 0.0;
  double pitch_deg = -90.0;
  /// An active view that the candidate would replace (kNoView: none). The candidate is then
  /// evaluated as if that view were deactivated, without changing the state: its ΔO equals
  /// deactivate_views({moving_view}) followed by this query without moving_view (bit for bit
  /// on a backend that updates h incrementally). Lets optimizers evaluate moves of many views in
  /// one batch, each against all the other views in place.
  std::uint32_t moving_view = kNoView;
};

struct CandidateResult {
  ViewPose pose;                     ///< the orientation chosen (or given)
  double delta_objective = 0.0;      ///< O(after activating a view at pose) − O(now, without the
                                     ///< moving view if one is named); < 0 is better
  std::uint32_t visible_samples = 0; ///< samples in the real frustum, facing, unoccluded, ≤ d_max,
                                     ///< that can still gain (h < h_max; others are never ray-cast;
                                     ///< with moving views, a backend may also count saturated samples
                                     ///< that another moving view of the call would open: zero gain)
};

/// Summary figures of the current state (all active views).
struct EngineFigures {
  double objective = 0.0;
  std::size_t num_samples = 0;
  std::size_t num_unseen = 0;            ///< |U|
  std::size_t num_active_views = 0;
  double fraction_unseen = 0.0;
  double fraction_h_ge_hmax = 0.0;
  double fraction_h_ge_1 = 0.0;
  double mean_h = 0.0;
  double h_quantiles[5] = {0, 0, 0, 0, 0};  ///< 5 %, 25 %, 50 %, 75 %, 95 %
  std::size_t num_observation_rays = 0;
  std::size_t observation_bytes = 0;     ///< memory held by observation lists
};
nlohmann::json to_json(const EngineFigures& figures);
/// Computes figures from per-sample h and observation counts (shared by all backends).
EngineFigures compute_figures(std::span<const float> h, std::span<const std::uint32_t> counts,
                              const ObjectiveParams& params);

/// The few figures an optimizer reports while it runs (progress lines, the objective history).
struct ProgressFigures {
  double objective = 0.0;
  std::size_t num_unseen = 0;
  double fraction_h_ge_hmax = 0.0;
};

/// A ray for closest-hit queries (rendering, tests).
struct Ray {
  Vec3f origin;
  Vec3f direction;   ///< need not be unit; t is in units of its length
  float t_min = 0.0f;
  float t_max = 1e30f;
};
struct Hit {
  float t = -1.0f;           ///< < 0: no hit
  std::uint32_t triangle = 0;
  float u = 0.0f, v = 0.0f;  ///< barycentrics of vertices 1 and 2
  bool hit() const { return t >= 0.0f; }
};

/// What a backend is like, for callers that adapt to it (one struct, so that a new capability is a
/// field, not a virtual).
struct BackendSpecs {
  std::string name;                   ///< the plugin's name, as in messages ("cpu backend: ...")
  /// A call with many candidates costs about as much as one with a few (a GPU: per-call latency
  /// dominates), so optimizers should rather ask for more candidates per call.
  bool prefers_wide_batches = false;
  /// A candidate naming a moving view gets bit for bit the ΔO and pose of the same candidate after
  /// deactivating that view (CandidateQuery::moving_view), as a backend that updates h
  /// incrementally with h_after_change does; otherwise the two agree to rounding.
  bool exact_moving_view_candidates = false;
};

/// The interface optimizers and the pipeline use. Backends derive from BackendBase
/// (engine/backend_base.h), which implements the view table and every argument check once.
class Backend {
 public:
  virtual ~Backend() = default;

  virtual BackendSpecs specs() const = 0;

  /// Builds acceleration structures and uploads samples. Throws DeviceError / InputError.
  virtual void setup(const EngineScene& scene) = 0;
  /// Human-readable description, e.g. "cpu: Embree 3.13 (robust), 2 threads".
  virtual std::string description() const = 0;

  // --- view set -------------------------------------------------------------------------------
  /// Replaces all views (ids 0..n-1, all active) and rebuilds every observation list.
  virtual void set_views(std::span<const ViewPose> views) = 0;
  /// Adds an active view and returns its id.
  virtual std::uint32_t add_view(const ViewPose& pose) = 0;
  virtual std::size_t num_views() const = 0;           ///< active and inactive
  virtual ViewPose view(std::uint32_t id) const = 0;
  virtual bool is_active(std::uint32_t id) const = 0;
  /// Removes the views' rays from the lists and updates h and O for the samples they saw.
  virtual void deactivate_views(std::span<const std::uint32_t> ids) = 0;
  /// Sets the poses and adds their rays (views must be inactive).
  virtual void activate_views(std::span<const std::uint32_t> ids, std::span<const ViewPose> poses) = 0;
  /// Moves active views to new poses: the same state as deactivate_views(ids) followed by
  /// activate_views(ids, poses). A backend may do it in one update (a GPU backend saves a
  /// refresh of h and O and its synchronisations).
  virtual void move_views(std::span<const std::uint32_t> ids, std::span<const ViewPose> poses) = 0;

  // --- queries against the current state --------------------------------------------------------
  /// For each candidate: the best orientation (spherical histogram search within the gimbal
  /// range, then exact under the real frustum) or the given one, and the exact ΔO of adding a
  /// view there to the active views. Candidates are independent of each other: each is
  /// evaluated against the same state.
  virtual void evaluate_candidates(std::span<const CandidateQuery> queries,
                                   std::span<CandidateResult> results) = 0;
  /// ΔO if the given active view were deactivated (≥ 0 for a useful view).
  virtual double removal_delta(std::uint32_t id) = 0;

  virtual double objective() const = 0;
  virtual EngineFigures figures() const = 0;
  /// The progress figures, kept up to date by the backend so that asking costs nothing (figures()
  /// copies and sorts every sample's h: tens of milliseconds, on a GPU backend more than a round).
  /// The default derives them from figures().
  virtual ProgressFigures progress() const;
  /// h(s) per sample (0 for unseen samples).
  virtual std::vector<float> sample_values() const = 0;
  /// Number of active views observing each sample.
  virtual std::vector<std::uint32_t> observation_counts() const = 0;
  /// The samples visible from a pose (sorted ids): in the frustum reduced by fov_margin_deg,
  /// facing the camera, within d_max, unoccluded.
  virtual std::vector<std::uint32_t> visible_samples(const ViewPose& pose) = 0;

  /// Closest hits against the proxy (for rendering and tests).
  virtual void intersect(std::span<const Ray> rays, std::span<Hit> hits) const = 0;
  /// Statistics for benchmarks (rays cast, candidates evaluated, timings). Free-form.
  virtual nlohmann::json statistics() const { return nlohmann::json::object(); }
  /// Optional micro-benchmark for `reconplan bench-engine`: a backend may time its own visibility
  /// pipeline against its raw ray-casting primitive on the same rays over the active views
  /// (e.g. {"engine_rays_per_s": .., "raw_rays_per_s": .., "rays": ..}). `request` may carry
  /// settings such as {"repetitions": 3}. The default reports nothing.
  virtual nlohmann::json microbenchmark(const nlohmann::json& request) {
    (void)request;
    return nlohmann::json::object();
  }
};

}  // namespace reconplan
