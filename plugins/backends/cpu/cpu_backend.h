#pragma once
// The `cpu` backend: the reconstructability engine on the CPU with Embree 3 and TBB (§4.2-4.3).
//
// Samples are kept in the cell order of a SampleGrid (internal ids), so a range query is a set
// of contiguous id ranges and a camera's rays into one cell are coherent. Visibility v(s, V):
// within d_max, facing the camera (angle to the normal below max_observation_angle_deg), inside
// the frustum reduced by fov_margin_deg, and the segment camera → sample unoccluded (it stops
// ray_epsilon_m short of the sample so that the sample's own surface does not occlude it).
// Observation lists are built once by set_views() and then updated per view; h of the samples a
// view sees is recomputed from their lists after every change, and O is kept as a double sum
// updated by the cost differences of those samples.
#include <algorithm>
#include <atomic>
#include <memory>
#include <map>
#include <vector>

#include <tbb/task_arena.h>

#include "embree_scene.h"
#include "observation_store.h"
#include "reconplan/config/parameters.h"
#include "reconplan/engine/backend_base.h"
#include "reconplan/engine/frustum.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/engine/orientation_search.h"
#include "reconplan/engine/sample_grid.h"
#include "reconplan/engine/visibility_rule.h"

namespace reconplan::cpu {

class CpuBackend final : public BackendBase {
 public:
  static ParameterSchema schema();
  explicit CpuBackend(const ParameterSet& params);
  ~CpuBackend() override;

  BackendSpecs specs() const override { return {"cpu", false, true}; }
  std::string description() const override;

  double objective() const override { return objective_; }
  EngineFigures figures() const override;
  ProgressFigures progress() const override;
  std::vector<float> sample_values() const override;
  std::vector<std::uint32_t> observation_counts() const override;
  std::vector<std::uint32_t> visible_samples(const ViewPose& pose) override;
  void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override;
  nlohmann::json statistics() const override;
  nlohmann::json microbenchmark(const nlohmann::json& request) override;

 private:
  void prepare_scene(const EngineScene& scene) override;
  void rebuild_views(std::size_t previous_views) override;
  void activate_rays(std::span<const std::uint32_t> ids) override;
  void deactivate_rays(std::span<const std::uint32_t> ids) override;
  void evaluate(std::span<const CandidateQuery> queries, std::span<CandidateResult> results) override;
  double view_removal_delta(std::uint32_t id) override;

  /// A candidate's moving view (CandidateQuery::moving_view), prepared once per state: h of the
  /// samples it sees as it would be without it, and which cells hold samples that it alone keeps
  /// at h_max (open without it, so the candidate's cell and sample culling must keep them).
  struct MovingView {
    std::uint32_t id = kNoView;
    /// The samples it sees, ascending (its view record's list). Searched (MovingCursor), not an
    /// array over all samples: a round prepares tens of moving views at once, and per-sample
    /// arrays of a city's 60 M samples would take gigabytes each.
    std::vector<std::uint32_t> samples;
    std::vector<float> h_without;          ///< per entry of samples
    std::vector<std::uint8_t> opens_cell;  ///< per grid cell: holds a sample open only without the view
  };
  /// A moving view's h without it at sample s (nullptr if the view does not see s), for ascending
  /// ids (a chunk's cells are ascending and so are their samples): galloping from the previous
  /// position, so a pass over a chunk costs about one step per sample instead of a binary search
  /// each (which was 14 % of a goth1 plan on the cpu). Ids that go backwards restart the search
  /// from the first entry, so any order stays correct.
  class MovingCursor {
   public:
    explicit MovingCursor(const MovingView* moving) : moving_(moving) {}
    const float* find(std::uint32_t s);

   private:
    const MovingView* moving_;
    std::size_t pos_ = 0;        ///< first entry not below the last id asked for
    std::uint32_t last_ = 0;
  };
  MovingView prepare_moving_view(std::uint32_t id) const;

  struct Filter {
    Vec3f centre = Vec3f::Zero();
    ViewRegion region;           ///< the directions accepted (engine/visibility_rule.h)
    bool only_open = false;      ///< skip samples with h ≥ h_max (their gain is 0 whatever happens)
    const MovingView* moving = nullptr;  ///< only_open: also keep its samples (without it they may be open)
    /// Frustum: world-space normals of its four side planes and its image plane, pointing out of
    /// it; a point p is outside if planes[i]·(p − centre) > 0 for some i (cell culling).
    float planes[5][3] = {};
  };
  /// True if no point of the cell can lie inside the filter's frustum.
  bool cell_outside_frustum(const Filter& f, std::uint32_t cell) const;
  Filter frustum_filter(const ViewPose& pose) const;
  /// Internal ids (ascending) of the unoccluded samples passing the filter.
  std::vector<std::uint32_t> gather_visible(const Filter& filter, std::vector<RTCRay>* rays_out = nullptr) const;
  /// Observation rays of view `view_id` at `position` for the given internal samples.
  std::vector<ObservationRay> observation_rays(const Vec3d& position, std::span<const std::uint32_t> samples,
                                               std::uint32_t view_id) const;
  CandidateResult evaluate_one(const CandidateQuery& query, const MovingView* moving) const;
  void activate_one(std::uint32_t id, const ViewPose& pose);
  void deactivate_one(std::uint32_t id);
  /// Δh of each sample if `rays[k]` joined (or, already in the list, left) the list of
  /// samples[k]: the pair terms with every other ray of the list (one heuristic ray_gains call).
  std::vector<float> h_changes(std::span<const std::uint32_t> samples, std::span<const ObservationRay> rays) const;
  /// After one view's rays joined (sign +1) or left (−1) the lists of `samples`: h += sign·Δh
  /// (a view changes h by exactly its pair terms, so nothing is recomputed), then the objective,
  /// the open-sample counts and the unseen count follow.
  void apply_h_changes(std::span<const std::uint32_t> samples, std::span<const float> delta_h, float sign,
                       const std::vector<double>& old_cost);
  std::vector<double> costs(std::span<const std::uint32_t> samples) const;

  // parameters
  double ray_epsilon_m_;
  double cell_size_m_;
  bool single_rays_;

  // scene
  std::unique_ptr<tbb::task_arena> arena_;
  std::unique_ptr<EmbreeScene> embree_;
  std::unique_ptr<SampleGrid> grid_;
  ObjectiveParams objective_params_;

  // samples in internal (cell) order
  std::vector<float> px_, py_, pz_, nx_, ny_, nz_;
  std::vector<std::uint32_t> external_of_;
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> open_in_cell_;  ///< samples with h < h_max per cell

  // state
  std::vector<float> h_;
  ObservationStore store_;
  std::vector<std::vector<std::uint32_t>> view_samples_;  ///< per view: internal ids it sees (ascending) while active
  double objective_ = 0.0;
  std::size_t num_unseen_ = 0;
  std::size_t num_open_ = 0;  ///< samples with h < h_max (Σ open_in_cell_)

  // statistics
  mutable std::atomic<std::uint64_t> rays_cast_{0};
  mutable std::atomic<std::uint64_t> candidates_{0};
  mutable std::atomic<std::uint64_t> candidate_ns_{0};
  std::uint64_t activations_ = 0, deactivations_ = 0, update_ns_ = 0, build_ns_ = 0;
  /// Moving views prepared since the last change of the state: an optimizer's round asks for
  /// the same views in several calls (vertices, then trial points) without changing anything.
  std::map<std::uint32_t, MovingView> moving_cache_;
};

}  // namespace reconplan::cpu
