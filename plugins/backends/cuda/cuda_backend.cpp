// Backend plugin `cuda`: the reconstructability engine on an NVIDIA GPU (see cuda_backend.h;
// parameters in schema()). Without nvcc at build time the plugin still loads (so that `reconplan
// plugins` lists it and `backend: auto` falls back to cpu), and creating it throws a DeviceError
// that says how to get a CUDA build.
#include "cuda_backend.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include <spdlog/spdlog.h>

#include "reconplan/config/option_schema.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/plugin/plugin.h"
#include "reconplan/util/error.h"

#if defined(RECONPLAN_WITH_CUDA)
#include "device_scene.h"
#include "device_status.h"
#include "engine_kernels.h"
#include "orientation_tables.h"
#include "reconplan/engine/frustum.h"
#include "reconplan/engine/orientation_search.h"
#include "sync_profile.h"
#include "visibility_pass.h"
#endif

namespace reconplan::cuda {

namespace {
[[maybe_unused]] constexpr const char* kNoCudaMessage =
    "cuda backend: this build of reconplan has no CUDA code (nvcc was not found when it was compiled); install the "
    "CUDA toolkit (nvcc) and rebuild, or set `backend: cpu` (or `backend: auto`)";
}  // namespace

namespace {

struct CudaBackendOptions {
  int device = 0;
  double ray_epsilon_m = 0.02;
  std::int64_t max_queries_per_launch = std::int64_t(1) << 26;
  bool time_kernels = false;
};

const OptionSchema<CudaBackendOptions>& cuda_option_schema() {
  static const OptionSchema<CudaBackendOptions> schema = [] {
    using O = CudaBackendOptions;
    OptionSchema<O> s;
    s.field("device", &O::device).range(0, 64).describe("CUDA device index");
    s.field("ray_epsilon_m", &O::ray_epsilon_m).range(0.0, 1.0).with_unit("m")
        .describe("visibility segments stop this short of the sample so its own surface does not occlude it");
    // Per pair: a RayGainQuery (16 B) and its candidate id (4 B) in VisibilityPass, a gain and a
    // list slot (4 B each) per group; a group with moving views adds their removal rays (20 B).
    s.field("max_queries_per_launch", &O::max_queries_per_launch).range(1 << 16, std::int64_t(1) << 30)
        .describe("visible (candidate, sample) pairs per launch group; bounds device memory (28 bytes a pair, 48 "
                  "with moving views)");
    s.field("time_kernels", &O::time_kernels)
        .describe("measure the GPU time of every phase with CUDA events (statistics: kernel_times); costs a few us "
                  "per phase");
    return s;
  }();
  return schema;
}

}  // namespace

ParameterSchema CudaBackend::schema() { return cuda_option_schema().schema(); }

#if defined(RECONPLAN_WITH_CUDA)

// The device is checked at construction, so that `backend: auto` (pipeline/backend_selection.cpp)
// can fall back to cpu on the DeviceError before any work is done.
CudaBackend::CudaBackend(const ParameterSet& params) {
  const CudaBackendOptions o = cuda_option_schema().read(params);
  device_index_ = o.device;
  ray_epsilon_m_ = o.ray_epsilon_m;
  max_queries_ = o.max_queries_per_launch;
  time_kernels_ = o.time_kernels;
  open_device(device_index_);
}

// ------------------------------------------------------------------------------------------------
struct DeviceState {
  DeviceInfo info;
  cudaStream_t stream = nullptr;
  std::unique_ptr<DeviceScene> scene;
  std::unique_ptr<VisibilityPass> pass;
  std::unique_ptr<DeviceOrientationTables> tables;
  VisibilityRules rules;
  ObjectiveParams params;
  ViewRegion search_band;  ///< the orientation search's elevation band

  // observation lists and per-sample state (internal order)
  DeviceBuffer<ObservationRay> rays;
  DeviceBuffer<std::uint32_t> offset, count, capacity;
  DeviceBuffer<float> h;
  DeviceBuffer<std::uint32_t> touched;  ///< per sample: rays added or removed since the last refresh
  std::size_t num_rays = 0;
  /// The next refresh recomputes h of every touched sample (set_views empties all lists without
  /// the incremental bookkeeping).
  bool recompute_touched = false;

  // scratch
  DeviceBuffer<std::uint32_t> slots, dirty, counters, group_begin, group_count, cursor;
  DeviceBuffer<float> values, gains, removal_gains, grouped, grouped_scratch;
  DeviceBuffer<DeviceCandidate> candidates;
  DeviceBuffer<OrientationRequest> requests;
  DeviceBuffer<OrientationResult> results;
  DeviceBuffer<long long> sum;
  DeviceBuffer<std::uint8_t> removed;
  DeviceBuffer<std::uint8_t> opened;              ///< VisibilityRules::opened_by_moving
  DeviceBuffer<std::uint8_t> open_clusters;       ///< VisibilityRules::open_clusters
  std::vector<std::uint32_t> opened_for;          ///< the moving views `opened` was made for
  std::uint64_t opened_version = ~0ull, state_version = 0;  ///< state_version: bumped by every refresh
  DeviceBuffer<RayGainQuery> view_rays;
  DeviceBuffer<float> hit_rays;
  DeviceBuffer<std::uint32_t> hits;

  double objective = 0.0;
  std::size_t num_unseen = 0, num_saturated = 0;

  // statistics
  std::uint64_t candidates_evaluated = 0, candidate_ns = 0, activations = 0, deactivations = 0, update_ns = 0,
                set_views_ns = 0, list_relocations = 0, candidate_rays = 0;
  double setup_s = 0.0;
  SyncProfile profile;

  ~DeviceState() {
    if (stream) cudaStreamDestroy(stream);
  }
  DeviceLists lists() {
    return {rays.data(), offset.data(), count.data(), capacity.data(), scene->num_samples()};
  }
  ObservationListsView lists_view() { return lists().view(); }
  void sync(const char* what) { profile.sync(stream, what); }
  /// Adds the wall time since t0 to the view updates' statistics.
  void charge_update(std::chrono::steady_clock::time_point t0) {
    update_ns += static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count());
  }
  std::uint32_t read_counter(int i, const char* what) {
    std::uint32_t v = 0;
    check_cuda(cudaMemcpyAsync(&v, counters.data() + i, sizeof v, cudaMemcpyDeviceToHost, stream), what);
    sync(what);
    return v;
  }
  void clear_counters() {
    check_cuda(cudaMemsetAsync(counters.data(), 0, counters.size() * sizeof(std::uint32_t), stream), "cudaMemsetAsync");
  }
  /// New list layout with room for each sample's count plus slack: copies the valid rays.
  void relocate(std::uint32_t slack) {
    const std::uint32_t n = scene->num_samples();
    std::vector<std::uint32_t> c = count.download("reading list counts");
    std::vector<std::uint32_t> cap(n), off(n);
    std::uint64_t total = 0;
    for (std::uint32_t s = 0; s < n; ++s) {
      cap[s] = c[s] + std::max<std::uint32_t>(slack, c[s] / 4);
      off[s] = static_cast<std::uint32_t>(total);
      total += cap[s];
    }
    if (total > 0xffffffffull) throw DeviceError("cuda backend: more than 2^32 observation rays");
    DeviceBuffer<ObservationRay> new_rays(std::max<std::uint64_t>(total, 1), "observation lists");
    DeviceBuffer<std::uint32_t> new_offset;
    new_offset.upload(off, "observation lists");
    launch_relocate_lists(lists(), new_rays.data(), new_offset.data(), stream);
    sync("relocating observation lists");
    rays = std::move(new_rays);
    offset = std::move(new_offset);
    capacity.upload(cap, "observation lists");
    ++list_relocations;
  }
  DeviceCandidate frustum_candidate(const ViewPose& pose, std::uint32_t view_id, bool only_open) const {
    DeviceCandidate c{};
    for (int a = 0; a < 3; ++a) c.position[a] = static_cast<float>(pose.position[a]);
    c.view_id = view_id;
    c.only_open = only_open ? 1u : 0u;
    c.moving_view = kCandidateViewId;
    c.region = frustum_region(pose);
    return c;
  }
  VisibilityRules rules_now() {
    VisibilityRules r = rules;
    r.h = h.data();
    r.lists = lists_view();
    return r;
  }
  /// The rays of the views marked in `removed` (as uploaded) and their pair terms with the rest of
  /// their lists: view_rays[0, n) and gains[0, n); returns n.
  std::uint32_t marked_view_rays(std::uint32_t num_views, const Heuristic& heuristic) {
    view_rays.reserve_discard(std::max<std::size_t>(view_rays.capacity(), scene->num_samples()), "the views' rays");
    clear_counters();
    launch_find_rays_of_views(lists(), removed.data(), num_views, view_rays.data(),
                              static_cast<std::uint32_t>(view_rays.capacity()), counters.data(), stream);
    const std::uint32_t found = read_counter(0, "finding the views' rays");
    if (found > view_rays.capacity()) {  // more rays than samples: grow and find them again
      view_rays.reserve_discard(found, "the views' rays");
      clear_counters();
      launch_find_rays_of_views(lists(), removed.data(), num_views, view_rays.data(), found, counters.data(), stream);
    }
    gains.reserve_discard(std::max<std::uint32_t>(found, 1), "ray gains");
    if (found > 0) heuristic.device_ray_gains(lists_view(), view_rays.data(), found, gains.data(), stream);
    return found;
  }
  /// Marks the saturated samples that a moving view of `ids` alone keeps at h_max (once per state).
  void prepare_moving_views(std::vector<std::uint32_t> ids, std::size_t num_views, const Heuristic& heuristic) {
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    // The marks of a superset serve as well (a sample opened by another moving view has zero
    // gain for a candidate whose own view does not open it): the later phases of a round ask
    // for fewer views than its first.
    if (opened_version == state_version && std::includes(opened_for.begin(), opened_for.end(), ids.begin(), ids.end()))
      return;
    auto phase = profile.phase(stream, "moving views: their rays and the samples they keep saturated");
    std::vector<std::uint8_t> mask(num_views, 0);
    for (std::uint32_t id : ids) mask[id] = 1;
    removed.upload_async(mask, stream, "moving views");
    const std::uint32_t n = marked_view_rays(static_cast<std::uint32_t>(num_views), heuristic);
    opened.reserve_discard(scene->num_samples(), "samples opened by moving views");
    opened.fill_zero(stream, "samples opened by moving views");
    launch_mark_opened(view_rays.data(), gains.data(), n, h.data(), count.data(), params.h_max, opened.data(), stream);
    opened_for = std::move(ids);
    opened_version = state_version;
  }
};

CudaBackend::~CudaBackend() = default;

void CudaBackend::prepare_scene(const EngineScene& scene) {
  const auto t0 = std::chrono::steady_clock::now();
  auto d = std::make_unique<DeviceState>();
  d->info = open_device(device_index_);
  d->profile.enable_kernel_timing(time_kernels_);
  if (!scene.heuristic->specs().has_device_code) {
    throw DeviceError("cuda backend: the heuristic plugin has no device code (it was built without nvcc, or it is "
                      "written for the CPU only); rebuild reconplan with the CUDA toolkit or set `backend: cpu`");
  }
  const SampleSet& samples = *scene.samples;
  const EngineOptions& o = scene.options;
  if (o.histogram_subdivisions > 5) {
    throw ConfigError("engine.histogram_subdivisions = " + std::to_string(o.histogram_subdivisions) +
                      ": the cuda backend supports at most 5 (10242 bins)");
  }
  // A blocking stream: the synchronous copies of DeviceBuffer (legacy stream) stay ordered with it.
  check_cuda(cudaStreamCreate(&d->stream), "creating a CUDA stream");

  d->params = o.objective;
  d->rules.limits = limits();
  d->rules.ray_epsilon_m = static_cast<float>(ray_epsilon_m_);
  d->rules.h_max = o.objective.h_max;
  d->search_band = search_band();
  d->tables = std::make_unique<DeviceOrientationTables>(orientation_search());

  d->scene = std::make_unique<DeviceScene>(*scene.proxy, samples);
  d->pass = std::make_unique<VisibilityPass>(*d->scene, static_cast<std::uint32_t>(max_queries_), d->profile);
  const std::uint32_t n = d->scene->num_samples();
  d->count.allocate(n, "observation counts");
  d->count.fill_zero(d->stream, "observation counts");
  d->offset.allocate(n, "observation lists");
  d->capacity.allocate(n, "observation lists");
  d->offset.fill_zero(d->stream, "observation lists");
  d->capacity.fill_zero(d->stream, "observation lists");
  d->h.allocate(n, "h(s)");
  d->h.fill_zero(d->stream, "h(s)");
  d->touched.allocate(n, "per-sample change counts");
  d->touched.fill_zero(d->stream, "per-sample change counts");
  d->counters.allocate(4, "counters");
  d->sum.allocate(1, "sums");
  d->sync("initialising the device state");
  d->relocate(2);
  d->setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  device_ = std::move(d);
  spdlog::info("cuda backend: {} on {}; {} samples, BVH of {} triangles ({} nodes, depth {}) built in {:.2f} s",
               description(), describe(device_->info), n, scene.proxy->num_triangles(),
               device_->scene->build_figures().bvh_nodes, device_->scene->build_figures().bvh_depth,
               device_->scene->build_figures().bvh_build_s);
}

std::string CudaBackend::description() const {
  if (!device_) return "cuda: not set up";
  return "cuda: " + device_->info.name + " (SAH BVH, fixed-point sums)";
}

void CudaBackend::refresh() {
  DeviceState& d = *device_;
  d.clear_counters();
  d.dirty.reserve_discard(d.scene->num_samples(), "dirty samples");
  // Samples that changed by one ray already have their new h (apply_ray_changes); the others
  // are recomputed from their lists.
  launch_collect_touched(d.lists(), d.touched.data(), d.recompute_touched ? 1u : 2u, d.dirty.data(),
                         d.counters.data(), d.stream);
  d.recompute_touched = false;
  const std::uint32_t dirty = d.read_counter(0, "collecting changed samples");
  auto phase = d.profile.phase(d.stream, "refresh: h of changed samples, O");
  if (dirty > 0) {
    d.values.reserve_discard(dirty, "h of changed samples");
    scene().heuristic->device_sample_values(d.lists_view(), d.dirty.data(), dirty, d.values.data(), d.stream);
    launch_scatter_values(d.dirty.data(), dirty, d.values.data(), d.h.data(), d.stream);
  }
  check_cuda(cudaMemsetAsync(d.sum.data(), 0, sizeof(long long), d.stream), "cudaMemsetAsync");
  d.clear_counters();
  launch_objective(d.h.data(), d.count.data(), d.scene->num_samples(), d.params, d.sum.data(), d.counters.data(),
                   d.stream);
  long long sum = 0;
  check_cuda(cudaMemcpyAsync(&sum, d.sum.data(), sizeof sum, cudaMemcpyDeviceToHost, d.stream), "reading O");
  std::uint32_t tallies[2] = {0, 0};  // unseen, at h_max
  check_cuda(cudaMemcpyAsync(tallies, d.counters.data(), sizeof tallies, cudaMemcpyDeviceToHost, d.stream),
             "reading O");
  d.sync("computing the objective");
  d.num_unseen = tallies[0];
  d.num_saturated = tallies[1];
  d.objective = static_cast<double>(sum) / kFixedPointScale;
  ++d.state_version;
}

void CudaBackend::add_rays(std::span<const std::uint32_t> ids) {
  DeviceState& d = *device_;
  if (ids.empty()) return;
  std::vector<DeviceCandidate> cands;
  cands.reserve(ids.size());
  for (std::uint32_t id : ids) cands.push_back(d.frustum_candidate(view(id), id, false));
  d.candidates.upload_async(cands, d.stream, "views to activate");
  d.pass->run(d.candidates.data(), static_cast<std::uint32_t>(cands.size()), d.rules_now(), d.stream,
              [&](const VisibleGroup& g) {
                if (g.num_queries == 0) return;
                auto phase = d.profile.phase(d.stream, "adding rays: pair terms, list writes");
                // Each new ray's pair terms with the rays already there: h grows by exactly that.
                d.gains.reserve_discard(g.num_queries, "ray gains");
                scene().heuristic->device_ray_gains(d.lists_view(), g.queries, g.num_queries, d.gains.data(),
                                                   d.stream);
                d.slots.reserve_discard(g.num_queries, "list slots");
                d.clear_counters();
                launch_reserve_slots(g.queries, g.num_queries, d.lists(), d.slots.data(), d.counters.data(),
                                     d.stream);
                // Room for a few more rays per list: moves refill the lists they leave, so a list
                // that overflowed once is likely to again.
                if (d.read_counter(0, "reserving list slots")) d.relocate(4);
                launch_write_rays(g.queries, g.num_queries, d.lists(), d.slots.data(), d.touched.data(), d.stream);
                launch_apply_ray_changes(g.queries, d.gains.data(), g.num_queries, 1.0f, d.touched.data(),
                                         d.count.data(), d.h.data(), d.stream);
                d.num_rays += g.num_queries;
              });
  refresh();
}

void CudaBackend::rebuild_views(std::size_t previous_views) {
  const auto t0 = std::chrono::steady_clock::now();
  DeviceState& d = *device_;
  d.profile.call_started("set_views");
  // Empty every list (marking them touched, so that their h is recomputed as well).
  if (previous_views > 0) {
    const std::vector<std::uint8_t> all(previous_views, 1);
    d.removed.upload_async(all, d.stream, "views to remove");
    launch_remove_views(d.lists(), d.removed.data(), static_cast<std::uint32_t>(all.size()), d.touched.data(),
                        nullptr, 0, nullptr, d.stream);
    d.recompute_touched = true;
  }
  d.num_rays = 0;
  std::vector<std::uint32_t> ids(num_views());
  for (std::size_t v = 0; v < ids.size(); ++v) ids[v] = static_cast<std::uint32_t>(v);
  if (ids.empty()) {
    refresh();
  } else {
    add_rays(ids);
  }
  d.set_views_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count();
}

void CudaBackend::deactivate_rays(std::span<const std::uint32_t> ids) {
  const auto t0 = std::chrono::steady_clock::now();
  device_->profile.call_started("deactivate_views");
  remove_rays(ids);
  refresh();
  device_->deactivations += ids.size();
  device_->charge_update(t0);
}

void CudaBackend::move_rays(std::span<const std::uint32_t> ids) {
  const auto t0 = std::chrono::steady_clock::now();
  device_->profile.call_started("move_views");
  remove_rays(ids);
  add_rays(ids);  // refreshes once for both changes
  device_->deactivations += ids.size();
  device_->activations += ids.size();
  device_->charge_update(t0);
}

void CudaBackend::remove_rays(std::span<const std::uint32_t> ids) {
  DeviceState& d = *device_;
  auto phase = d.profile.phase(d.stream, "removing rays");
  std::vector<std::uint8_t> removed(num_views(), 0);
  for (std::uint32_t id : ids) removed[id] = 1;
  d.removed.upload_async(removed, d.stream, "views to deactivate");
  const auto num_views = static_cast<std::uint32_t>(removed.size());
  // One scan removes the rays and collects them; their pair terms with the rest of their lists
  // are then taken from the lists without them (the same terms: a ray's own view is skipped).
  d.view_rays.reserve_discard(std::max<std::size_t>(d.view_rays.capacity(), d.scene->num_samples()), "the views' rays");
  d.clear_counters();
  launch_remove_views(d.lists(), d.removed.data(), num_views, d.touched.data(), d.view_rays.data(),
                      static_cast<std::uint32_t>(d.view_rays.capacity()), d.counters.data(), d.stream);
  const std::uint32_t found = d.read_counter(0, "removing the views' rays");
  if (found <= d.view_rays.capacity()) {
    d.gains.reserve_discard(std::max<std::uint32_t>(found, 1), "ray gains");
    if (found > 0) scene().heuristic->device_ray_gains(d.lists_view(), d.view_rays.data(), found, d.gains.data(), d.stream);
    launch_apply_ray_changes(d.view_rays.data(), d.gains.data(), found, -1.0f, d.touched.data(), d.count.data(),
                             d.h.data(), d.stream);
  } else {
    d.recompute_touched = true;  // more rays than the buffer held: h of every touched sample from its list
  }
}

void CudaBackend::activate_rays(std::span<const std::uint32_t> ids) {
  const auto t0 = std::chrono::steady_clock::now();
  device_->profile.call_started("activate_views");
  add_rays(ids);
  device_->activations += ids.size();
  device_->charge_update(t0);
}

void CudaBackend::evaluate(std::span<const CandidateQuery> queries, std::span<CandidateResult> results) {
  if (queries.empty()) return;
  const auto t0 = std::chrono::steady_clock::now();
  device_->profile.call_started("evaluate_candidates");
  DeviceState& d = *device_;
  const std::size_t k = queries.size();
  bool any_moving = false;
  std::vector<DeviceCandidate> cands(k);
  std::vector<OrientationRequest> requests(k);
  for (std::size_t i = 0; i < k; ++i) {
    const CandidateQuery& q = queries[i];
    ViewPose pose;
    pose.position = q.position;
    pose.yaw_deg = q.yaw_deg;
    pose.pitch_deg = q.pitch_deg;
    // A moving view's candidate carries its id: ray gains then skip the view's present ray.
    const bool moving = q.moving_view != kNoView;
    cands[i] = d.frustum_candidate(pose, moving ? q.moving_view : kCandidateViewId, true);
    if (moving) {
      cands[i].moving_view = q.moving_view;
      any_moving = true;
    }
    OrientationRequest& r = requests[i];
    r = OrientationRequest{};
    r.search = q.search_orientation ? 1u : 0u;
    r.yaw_deg = static_cast<float>(q.yaw_deg);
    r.pitch_deg = static_cast<float>(q.pitch_deg);
    r.rotation = camera_rotation(pose);
    if (q.search_orientation) cands[i].region = d.search_band;
  }
  VisibilityRules rules = d.rules_now();
  if (any_moving) {
    std::vector<std::uint32_t> moving;
    for (const CandidateQuery& q : queries) {
      if (q.moving_view != kNoView) moving.push_back(q.moving_view);
    }
    d.prepare_moving_views(std::move(moving), num_views(), *scene().heuristic);
    rules.opened_by_moving = d.opened.data();
  }
  {
    auto phase = d.profile.phase(d.stream, "marking open clusters");
    d.open_clusters.reserve_discard(std::max<std::uint32_t>(d.scene->samples().num_clusters, 1), "open clusters");
    launch_mark_open_clusters(d.scene->samples(), d.h.data(), rules.h_max, rules.opened_by_moving,
                              d.open_clusters.data(), d.stream);
  }
  rules.open_clusters = d.open_clusters.data();
  d.candidates.upload_async(cands, d.stream, "candidates");
  d.requests.upload_async(requests, d.stream, "candidates");
  const unsigned long long rays_before = d.pass->rays_traced();
  // Every group writes its results in place; they are read once, after the last group.
  d.results.reserve_discard(k, "candidate results");
  d.pass->run(d.candidates.data(), static_cast<std::uint32_t>(k), rules, d.stream, [&](const VisibleGroup& g) {
    const std::uint32_t m = g.num_candidates;
    MovingRemoval removal;
    {
      auto phase = d.profile.phase(d.stream, "pair terms of visible samples");
      if (g.num_queries > 0) {
        d.gains.reserve_discard(g.num_queries, "ray gains");
        scene().heuristic->device_ray_gains(d.lists_view(), g.queries, g.num_queries, d.gains.data(), d.stream);
      }
      if (g.removal_index) {  // the moving views' rays: their pair terms give h without them
        d.removal_gains.reserve_discard(std::max<std::uint32_t>(g.num_removal, 1), "ray gains");
        if (g.num_removal > 0) {
          scene().heuristic->device_ray_gains(d.lists_view(), g.removal, g.num_removal, d.removal_gains.data(),
                                             d.stream);
        }
        removal.index = g.removal_index;
        removal.delta_h = d.removal_gains.data();
      }
    }
    {
      auto phase = d.profile.phase(d.stream, "grouping per candidate");
      d.group_count.reserve_discard(m, "candidate groups");
      d.group_count.fill_zero(d.stream, "candidate groups");
      launch_count_per_candidate(g.candidate, g.num_queries, g.first_candidate, d.group_count.data(), d.stream);
      d.group_begin.reserve_discard(m, "candidate groups");
      d.cursor.reserve_discard(m, "candidate groups");
      launch_group_offsets(d.group_count.data(), m, d.group_begin.data(), d.cursor.data(), d.stream);
      // Every query belongs to one candidate of the group: the groups fill num_queries entries.
      d.grouped.reserve_discard(4 * std::max<std::size_t>(g.num_queries, 1), "grouped candidate samples");
      d.grouped_scratch.reserve_discard(4 * std::max<std::size_t>(g.num_queries, 1), "grouped candidate samples");
      launch_group_gains(g.queries, g.candidate, d.gains.data(), g.num_queries, d.h.data(), d.count.data(),
                         d.params, d.scene->samples(), d.candidates.data(), g.first_candidate, removal,
                         d.cursor.data(), d.grouped.data(), d.stream);
    }
    auto phase = d.profile.phase(d.stream, "orientation search");
    launch_orientation_search(d.tables->view(), d.requests.data() + g.first_candidate, m, d.group_begin.data(),
                              d.group_count.data(), d.grouped.data(), d.grouped_scratch.data(),
                              d.results.data() + g.first_candidate, d.stream);
  }, any_moving);
  std::vector<OrientationResult> host_results(k);
  check_cuda(cudaMemcpyAsync(host_results.data(), d.results.data(), k * sizeof(OrientationResult),
                             cudaMemcpyDeviceToHost, d.stream),
             "reading candidate results");
  d.sync("searching orientations");
  const OrientationGrid& grid = orientation_search().grid();
  for (std::size_t i = 0; i < k; ++i) {
    const OrientationResult& r = host_results[i];
    CandidateResult& out = results[i];
    out.pose.position = queries[i].position;
    if (queries[i].search_orientation) {
      out.pose.yaw_deg = grid.yaw_deg(r.yaw_index);
      out.pose.pitch_deg = grid.pitch_deg(r.pitch_index);
    } else {
      out.pose.yaw_deg = wrap_yaw_deg(queries[i].yaw_deg);
      out.pose.pitch_deg = queries[i].pitch_deg;
    }
    out.delta_objective = -static_cast<double>(r.gain_fixed) / kFixedPointScale;
    out.visible_samples = r.count;
  }
  d.candidate_rays += d.pass->rays_traced() - rays_before;
  d.candidates_evaluated += k;
  d.candidate_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count();
}

double CudaBackend::view_removal_delta(std::uint32_t id) {
  DeviceState& d = *device_;
  d.profile.call_started("removal_delta");
  d.view_rays.reserve_discard(d.scene->num_samples(), "the view's rays");
  d.clear_counters();
  launch_find_view_rays(d.lists(), id, d.view_rays.data(), d.counters.data(), d.stream);
  const std::uint32_t n = d.read_counter(0, "finding the view's rays");
  if (n == 0) return 0.0;
  d.gains.reserve_discard(n, "ray gains");
  scene().heuristic->device_ray_gains(d.lists_view(), d.view_rays.data(), n, d.gains.data(), d.stream);
  check_cuda(cudaMemsetAsync(d.sum.data(), 0, sizeof(long long), d.stream), "cudaMemsetAsync");
  launch_removal_delta(d.view_rays.data(), d.gains.data(), n, d.h.data(), d.count.data(), d.params, d.sum.data(),
                       d.stream);
  long long sum = 0;
  check_cuda(cudaMemcpyAsync(&sum, d.sum.data(), sizeof sum, cudaMemcpyDeviceToHost, d.stream), "reading ΔO");
  d.sync("computing the removal delta");
  return static_cast<double>(sum) / kFixedPointScale;
}

double CudaBackend::objective() const {
  require_setup("objective");
  return device_->objective;
}

ProgressFigures CudaBackend::progress() const {
  require_setup("progress");
  const DeviceState& d = *device_;
  const double n = d.scene->num_samples();
  return {d.objective, d.num_unseen, n > 0 ? static_cast<double>(d.num_saturated) / n : 0.0};
}

EngineFigures CudaBackend::figures() const {
  require_setup("figures");
  DeviceState& d = *device_;
  const std::vector<float> h = d.h.download("reading h");
  const std::vector<std::uint32_t> counts = d.count.download("reading observation counts");
  EngineFigures f = compute_figures(h, counts, d.params);
  for (std::uint32_t v = 0; v < num_views(); ++v) f.num_active_views += is_active(v);
  std::size_t rays = 0;
  for (std::uint32_t c : counts) rays += c;
  f.num_observation_rays = rays;
  f.observation_bytes = d.rays.capacity() * sizeof(ObservationRay);
  return f;
}

std::vector<float> CudaBackend::sample_values() const {
  require_setup("sample_values");
  const std::vector<float> h = device_->h.download("reading h");
  std::vector<float> out(h.size());
  for (std::uint32_t k = 0; k < h.size(); ++k) out[device_->scene->external(k)] = h[k];
  return out;
}

std::vector<std::uint32_t> CudaBackend::observation_counts() const {
  require_setup("observation_counts");
  const std::vector<std::uint32_t> c = device_->count.download("reading observation counts");
  std::vector<std::uint32_t> out(c.size());
  for (std::uint32_t k = 0; k < c.size(); ++k) out[device_->scene->external(k)] = c[k];
  return out;
}

std::vector<std::uint32_t> CudaBackend::visible_samples(const ViewPose& pose) {
  require_setup("visible_samples");
  DeviceState& d = *device_;
  const std::vector<DeviceCandidate> cand{d.frustum_candidate(pose, kCandidateViewId, false)};
  d.candidates.upload_async(cand, d.stream, "the pose");
  std::vector<std::uint32_t> out;
  d.pass->run(d.candidates.data(), 1, d.rules_now(), d.stream, [&](const VisibleGroup& g) {
    std::vector<RayGainQuery> q(g.num_queries);
    if (!q.empty()) {
      check_cuda(cudaMemcpyAsync(q.data(), g.queries, q.size() * sizeof(RayGainQuery), cudaMemcpyDeviceToHost, d.stream),
                 "reading visible samples");
      d.sync("reading visible samples");
    }
    for (const RayGainQuery& r : q) out.push_back(d.scene->external(r.sample));
  });
  std::sort(out.begin(), out.end());
  return out;
}

void CudaBackend::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
  require_setup("intersect");
  if (rays.size() != hits.size()) throw Error("cuda backend: intersect: rays and hits differ in length");
  if (rays.empty()) return;
  DeviceState& d = *device_;
  std::vector<float> packed(8 * rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Ray& r = rays[i];
    float* p = packed.data() + 8 * i;
    p[0] = r.origin.x(), p[1] = r.origin.y(), p[2] = r.origin.z(), p[3] = r.t_min;
    p[4] = r.direction.x(), p[5] = r.direction.y(), p[6] = r.direction.z(), p[7] = r.t_max;
  }
  d.hit_rays.upload_async(packed, d.stream, "rays");
  d.hits.reserve_discard(4 * rays.size(), "hits");
  launch_closest_hits(d.hit_rays.data(), static_cast<std::uint32_t>(rays.size()), d.scene->bvh(), d.hits.data(),
                      d.stream);
  std::vector<std::uint32_t> out(4 * rays.size());
  check_cuda(cudaMemcpyAsync(out.data(), d.hits.data(), out.size() * sizeof(std::uint32_t), cudaMemcpyDeviceToHost,
                             d.stream),
             "reading hits");
  d.sync("intersecting rays");
  for (std::size_t i = 0; i < rays.size(); ++i) {
    Hit h;
    std::memcpy(&h.t, &out[4 * i], sizeof(float));
    h.triangle = out[4 * i + 1];
    std::memcpy(&h.u, &out[4 * i + 2], sizeof(float));
    std::memcpy(&h.v, &out[4 * i + 3], sizeof(float));
    if (!(h.t >= 0.0f)) h = Hit{};
    hits[i] = h;
  }
}

nlohmann::json CudaBackend::statistics() const {
  if (!device_) return {{"available", false}};
  const DeviceState& d = *device_;
  nlohmann::json j;
  j["device"] = describe(d.info);
  j["rays_cast"] = d.pass->rays_traced();
  j["candidate_rays"] = d.candidate_rays;
  j["candidates_evaluated"] = d.candidates_evaluated;
  j["candidate_seconds"] = d.candidate_ns * 1e-9;
  j["candidates_per_second"] = d.candidate_ns ? d.candidates_evaluated / (d.candidate_ns * 1e-9) : 0.0;
  j["activations"] = d.activations;
  j["deactivations"] = d.deactivations;
  j["update_seconds"] = d.update_ns * 1e-9;
  j["set_views_seconds"] = d.set_views_ns * 1e-9;
  j["setup_seconds"] = d.setup_s;
  j["bvh_build_seconds"] = d.scene->build_figures().bvh_build_s;
  j["bvh_nodes"] = d.scene->build_figures().bvh_nodes;
  j["bvh_depth"] = d.scene->build_figures().bvh_depth;
  j["observation_ray_bytes"] = d.rays.capacity() * sizeof(ObservationRay);
  j["bytes_per_observation_ray"] = sizeof(ObservationRay);
  j["list_relocations"] = d.list_relocations;
  j["device_bytes_now"] = DeviceMemoryTally::current().load();
  j["device_bytes_peak"] = DeviceMemoryTally::peak().load();
  j["synchronizations"] = d.profile.to_json();
  if (time_kernels_) j["kernel_times"] = d.profile.kernel_times();
  return j;
}

nlohmann::json CudaBackend::microbenchmark(const nlohmann::json& request) {
  require_setup("microbenchmark");
  DeviceState& d = *device_;
  const int repetitions = std::max(1, request.value("repetitions", 1));
  std::vector<DeviceCandidate> frusta, reach;
  for (std::uint32_t v = 0; v < num_views(); ++v) {
    if (!is_active(v)) continue;
    frusta.push_back(d.frustum_candidate(view(v), v, false));
    DeviceCandidate r = frusta.back();
    r.region = d.search_band;
    reach.push_back(r);
  }
  nlohmann::json out;
  out["views"] = frusta.size();
  out["device"] = describe(d.info);
  if (frusta.empty()) return out;
  auto time_pass = [&](const std::vector<DeviceCandidate>& cands, const char* name) {
    d.candidates.upload_async(cands, d.stream, "benchmark candidates");
    d.sync("uploading benchmark candidates");
    std::vector<double> seconds;
    unsigned long long rays = 0, visible = 0;
    for (int rep = 0; rep <= repetitions; ++rep) {  // the first pass warms up
      const unsigned long long before = d.pass->rays_traced();
      visible = 0;
      const auto t0 = std::chrono::steady_clock::now();
      d.pass->run(d.candidates.data(), static_cast<std::uint32_t>(cands.size()), d.rules_now(), d.stream,
                  [&](const VisibleGroup& g) { visible += g.num_queries; });
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rays = d.pass->rays_traced() - before;
      if (rep > 0) seconds.push_back(s);
    }
    std::sort(seconds.begin(), seconds.end());
    const double median = seconds[seconds.size() / 2];
    out[name] = {{"rays", rays}, {"visible", visible}, {"median_seconds", median},
                 {"rays_per_s", median > 0 ? rays / median : 0.0}};
    return median > 0 ? rays / median : 0.0;
  };
  // The engine's visibility of the active views (as set_views computes it) and the
  // orientation-search workload (every sample in reach of each view position).
  out["engine_rays_per_s"] = time_pass(frusta, "frusta");
  out["search_rays_per_s"] = time_pass(reach, "reach");
  out["repetitions"] = repetitions;
  return out;
}

}  // namespace reconplan::cuda

RECONPLAN_EXPORT_PLUGIN(reconplan::Backend, reconplan::cuda::CudaBackend, "cuda",
                        "Reconstructability engine on an NVIDIA GPU: SAH BVH visibility, device observation lists")

#else  // built without nvcc

namespace {
[[noreturn]] void* create_without_cuda(const ParameterSet&) { throw DeviceError(kNoCudaMessage); }
}  // namespace

}  // namespace reconplan::cuda

RECONPLAN_EXPORT_PLUGIN_FACTORY(reconplan::Backend, &reconplan::cuda::CudaBackend::schema,
                                &reconplan::cuda::create_without_cuda, "cuda",
                                // The same summary as a CUDA build's: docs/parameters.md is one page for
                                // both (creating the plugin says that this build has no CUDA code).
                                "Reconstructability engine on an NVIDIA GPU: SAH BVH visibility, device observation lists")
#endif
