// Backend plugin `cpu`: the reconstructability engine with Embree 3 and TBB (parameters in schema()).
#include "cpu_backend.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>

#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "reconplan/config/option_schema.h"
#include "reconplan/engine/view_transition_checks.h"
#include "reconplan/plugin/plugin.h"
#include "reconplan/util/error.h"
#include "reconplan/util/progress.h"
#include "reconplan/util/termination.h"

namespace reconplan::cpu {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::uint32_t kCandidateView = kNoView;  // rays of a candidate pair with every listed ray
constexpr std::uint32_t kChunkSamples = 2048;          // samples per parallel work item

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

}  // namespace

namespace {

struct CpuBackendOptions {
  double ray_epsilon_m = 0.02;
  double cell_size_m = 0.0;
  bool single_rays = false;
};

const OptionSchema<CpuBackendOptions>& cpu_option_schema() {
  static const OptionSchema<CpuBackendOptions> schema = [] {
    using O = CpuBackendOptions;
    OptionSchema<O> s;
    s.field("ray_epsilon_m", &O::ray_epsilon_m).range(0.0, 1.0).with_unit("m")
        .describe("visibility segments stop this short of the sample so its own surface does not occlude it");
    s.field("cell_size_m", &O::cell_size_m).range(0.0, 1000.0).with_unit("m")
        .describe("sample grid cell size for range queries; 0: d_max / 10 (at least 1 m)");
    s.field("occlusion", &O::single_rays, std::vector<std::pair<std::string, bool>>{{"stream", false}, {"single", true}})
        .describe("Embree occlusion queries: coherent streams (rtcOccluded1M per cell batch) or single rays (rtcOccluded1)");
    return s;
  }();
  return schema;
}

}  // namespace

ParameterSchema CpuBackend::schema() { return cpu_option_schema().schema(); }

CpuBackend::CpuBackend(const ParameterSet& params) {
  const CpuBackendOptions o = cpu_option_schema().read(params);
  ray_epsilon_m_ = o.ray_epsilon_m;
  cell_size_m_ = o.cell_size_m;
  single_rays_ = o.single_rays;
}

CpuBackend::~CpuBackend() = default;

void CpuBackend::prepare_scene(const EngineScene& scene) {
  const SampleSet& samples = *scene.samples;
  objective_params_ = scene.options.objective;
  const int threads = scene.options.threads;
  arena_ = threads > 0 ? std::make_unique<tbb::task_arena>(threads) : std::make_unique<tbb::task_arena>();
  arena_->execute([&] {
    embree_ = std::make_unique<EmbreeScene>(*scene.proxy);
    const double cell = cell_size_m_ > 0.0 ? cell_size_m_ : std::max(1.0, limits().max_distance_m / 10.0);
    grid_ = std::make_unique<SampleGrid>(samples.positions, static_cast<float>(cell));
  });

  const std::size_t n = samples.size();
  px_.resize(n), py_.resize(n), pz_.resize(n), nx_.resize(n), ny_.resize(n), nz_.resize(n);
  external_of_ = grid_->sorted_ids();
  cell_of_.resize(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t s = external_of_[k];
    const Vec3f& p = samples.positions[s];
    const Vec3f& nn = samples.normals[s];
    px_[k] = p.x(), py_[k] = p.y(), pz_[k] = p.z();
    nx_[k] = nn.x(), ny_[k] = nn.y(), nz_[k] = nn.z();
    cell_of_[k] = grid_->cell_of_sorted(k);
  }
  spdlog::debug("cpu backend: {} samples in {} cells of {:.2f} m, d_max {:.1f} m", n, grid_->num_cells(),
                grid_->cell_size(), limits().max_distance_m);
}

std::string CpuBackend::description() const {
  const int threads = arena_ ? arena_->max_concurrency() : tbb::this_task_arena::max_concurrency();
  return "cpu: Embree " + (embree_ ? embree_->version() : std::string("3")) + " (robust, " +
         (single_rays_ ? "single rays" : "coherent streams") + "), " + std::to_string(threads) + " threads";
}

const float* CpuBackend::MovingCursor::find(std::uint32_t s) {
  if (!moving_) return nullptr;
  const std::vector<std::uint32_t>& ids = moving_->samples;
  if (s < last_) pos_ = 0;  // not ascending: search from the start
  last_ = s;
  // Gallop: the first entry >= s lies in [pos_ + step / 2, pos_ + step) for the first step whose
  // last entry, ids[pos_ + step - 1], is not below s.
  std::size_t step = 1;
  while (pos_ + step < ids.size() && ids[pos_ + step - 1] < s) step *= 2;
  const auto begin = ids.begin() + static_cast<std::ptrdiff_t>(pos_ + step / 2);
  const auto end = ids.begin() + static_cast<std::ptrdiff_t>(std::min(pos_ + step, ids.size()));
  pos_ = static_cast<std::size_t>(std::lower_bound(begin, end, s) - ids.begin());
  return pos_ < ids.size() && ids[pos_] == s ? &moving_->h_without[pos_] : nullptr;
}

CpuBackend::Filter CpuBackend::frustum_filter(const ViewPose& pose) const {
  Filter f;
  f.centre = pose.position.cast<float>();
  f.region = frustum_region(pose);
  const CameraRotation& rot = f.region.rotation;
  // Outward plane normals in camera coordinates (x right, y down, z forward), mapped to the world
  // by the transposed rotation: n_world = n.x·right + n.y·down + n.z·forward.
  const float tw = limits().frustum.tan_half_width, th = limits().frustum.tan_half_height;
  const float camera_normals[5][3] = {{1, 0, -tw}, {-1, 0, -tw}, {0, 1, -th}, {0, -1, -th}, {0, 0, -1}};
  for (int i = 0; i < 5; ++i) {
    for (int a = 0; a < 3; ++a) {
      f.planes[i][a] = camera_normals[i][0] * rot.right[a] + camera_normals[i][1] * rot.down[a] +
                       camera_normals[i][2] * rot.forward[a];
    }
  }
  return f;
}

bool CpuBackend::cell_outside_frustum(const Filter& f, std::uint32_t cell) const {
  // The box is outside a plane if even its corner nearest the frustum is: n·(c − o) − Σ|n_a|·e_a > 0.
  const Box3f& box = grid_->cell_box(cell);
  const Vec3f c = box.center() - f.centre;
  const Vec3f e = 0.5f * box.diagonal();
  for (const auto& n : f.planes) {
    const float nearest = n[0] * c.x() + n[1] * c.y() + n[2] * c.z() -
                          (std::fabs(n[0]) * e.x() + std::fabs(n[1]) * e.y() + std::fabs(n[2]) * e.z());
    if (nearest > 1e-4f) return true;
  }
  return false;
}

std::vector<std::uint32_t> CpuBackend::gather_visible(const Filter& f, std::vector<RTCRay>* rays_out) const {
  std::vector<std::uint32_t> cells;
  grid_->cells_in_ball(f.centre, limits().max_distance_m, cells);
  std::vector<std::uint32_t> kept;
  kept.reserve(cells.size());
  for (std::uint32_t c : cells) {
    if (f.only_open && open_in_cell_[c] == 0 && !(f.moving && f.moving->opens_cell[c])) continue;
    if (f.region.use_frustum && cell_outside_frustum(f, c)) continue;
    kept.push_back(c);
  }
  // Chunks of consecutive cells with about kChunkSamples samples each.
  std::vector<std::uint32_t> chunk_begin;
  std::uint32_t acc = kChunkSamples;
  for (std::uint32_t i = 0; i < kept.size(); ++i) {
    if (acc >= kChunkSamples) chunk_begin.push_back(i), acc = 0;
    acc += grid_->cell_end(kept[i]) - grid_->cell_begin(kept[i]);
  }
  chunk_begin.push_back(static_cast<std::uint32_t>(kept.size()));
  const std::size_t num_chunks = chunk_begin.size() - 1;
  std::vector<std::vector<std::uint32_t>> found(num_chunks);
  std::vector<std::vector<RTCRay>> found_rays(rays_out ? num_chunks : 0);
  std::atomic<std::uint64_t> cast{0};
  const float eps = static_cast<float>(ray_epsilon_m_);
  const float centre[3] = {f.centre.x(), f.centre.y(), f.centre.z()};
  const bool open_only = f.only_open;
  const MovingView* moving = f.moving;
  const float h_max = objective_params_.h_max;

  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, num_chunks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<std::uint32_t> ids;
    std::vector<RTCRay> rays;
    for (std::size_t chunk = r.begin(); chunk < r.end(); ++chunk) {
      ids.clear();
      rays.clear();
      MovingCursor without_moving(moving);
      for (std::uint32_t i = chunk_begin[chunk]; i < chunk_begin[chunk + 1]; ++i) {
        const std::uint32_t c = kept[i];
        for (std::uint32_t s = grid_->cell_begin(c); s < grid_->cell_end(c); ++s) {
          if (open_only && !sample_is_open(h_[s], h_max)) {
            // Saturated, unless only the moving view keeps it there (the state without it decides).
            const float* without = without_moving.find(s);
            if (!without || !sample_is_open(*without, h_max)) continue;
          }
          float dist;
          if (!passes_visibility_tests(px_[s] - centre[0], py_[s] - centre[1], pz_[s] - centre[2], nx_[s], ny_[s],
                                       nz_[s], limits(), f.region, dist)) {
            continue;
          }
          const float p[3] = {px_[s], py_[s], pz_[s]};
          RTCRay ray;
          make_segment_ray(centre, p, eps, ray);
          ids.push_back(s);
          rays.push_back(ray);
        }
      }
      if (!rays.empty()) {
        if (single_rays_) {
          embree_->occluded_single(rays.data(), rays.size());
        } else {
          embree_->occluded_stream(rays.data(), rays.size());
        }
      }
      cast.fetch_add(rays.size(), std::memory_order_relaxed);
      auto& out = found[chunk];
      for (std::size_t k = 0; k < ids.size(); ++k) {
        if (!ray_occluded(rays[k])) out.push_back(ids[k]);
      }
      if (rays_out) {
        // The benchmark wants the rays as cast: reset tfar, which the query overwrote.
        for (std::size_t k = 0; k < ids.size(); ++k) {
          const float p[3] = {px_[ids[k]], py_[ids[k]], pz_[ids[k]]};
          make_segment_ray(centre, p, eps, rays[k]);
        }
        found_rays[chunk] = rays;
      }
    }
  });
  rays_cast_.fetch_add(cast.load(), std::memory_order_relaxed);
  std::size_t total = 0;
  for (const auto& v : found) total += v.size();
  std::vector<std::uint32_t> out;
  out.reserve(total);
  for (const auto& v : found) out.insert(out.end(), v.begin(), v.end());
  if (rays_out) {
    for (const auto& v : found_rays) rays_out->insert(rays_out->end(), v.begin(), v.end());
  }
  return out;
}

std::vector<ObservationRay> CpuBackend::observation_rays(const Vec3d& position, std::span<const std::uint32_t> samples,
                                                         std::uint32_t view_id) const {
  std::vector<ObservationRay> rays(samples.size());
  const float c[3] = {static_cast<float>(position.x()), static_cast<float>(position.y()),
                      static_cast<float>(position.z())};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, samples.size(), 4096), [&](const auto& r) {
    for (std::size_t k = r.begin(); k < r.end(); ++k) {
      const std::uint32_t s = samples[k];
      const float p[3] = {px_[s], py_[s], pz_[s]}, n[3] = {nx_[s], ny_[s], nz_[s]};
      rays[k] = make_observation_ray(p, n, c, view_id);
    }
  });
  return rays;
}

std::vector<double> CpuBackend::costs(std::span<const std::uint32_t> samples) const {
  std::vector<double> out(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    out[k] = sample_cost(h_[samples[k]], store_.count(samples[k]), objective_params_);
  }
  return out;
}

std::vector<float> CpuBackend::h_changes(std::span<const std::uint32_t> samples,
                                         std::span<const ObservationRay> rays) const {
  std::vector<RayGainQuery> queries(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) queries[k] = RayGainQuery{samples[k], rays[k]};
  std::vector<float> delta(samples.size());
  if (!queries.empty()) scene().heuristic->ray_gains(store_.view(), queries, delta);
  return delta;
}

void CpuBackend::apply_h_changes(std::span<const std::uint32_t> samples, std::span<const float> delta_h, float sign,
                                 const std::vector<double>& old_cost) {
  const float h_max = objective_params_.h_max;
  double delta = 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const std::uint32_t s = samples[k];
    const bool was_open = h_[s] < h_max;
    h_[s] = h_after_change(h_[s], sign * delta_h[k], store_.count(s));
    const bool open = h_[s] < h_max;
    if (was_open != open) {
      open ? ++open_in_cell_[cell_of_[s]] : --open_in_cell_[cell_of_[s]];
      open ? ++num_open_ : --num_open_;
    }
    delta += sample_cost(h_[s], store_.count(s), objective_params_) - old_cost[k];
  }
  objective_ += delta;
}

void CpuBackend::rebuild_views(std::size_t) {
  const auto t0 = now_ns();
  std::vector<ViewPose> poses(num_views());
  for (std::uint32_t v = 0; v < poses.size(); ++v) poses[v] = view(v);
  const std::size_t n = px_.size();
  // The old views' lists go before the new ones are gathered: a city-size plan holds one set.
  std::vector<std::vector<std::uint32_t>>().swap(view_samples_);
  store_.release();
  std::vector<std::vector<std::uint32_t>> samples_of_view(poses.size());
  Progress progress("cpu backend: visibility of the views", poses.size());  // minutes on a district
  std::atomic<std::size_t> gathered{0};
  arena_->execute([&] {
    tbb::parallel_for(std::size_t(0), poses.size(), [&](std::size_t v) {
      // Seconds to minutes for a large network: after Ctrl-C the rest is skipped and the
      // caller's next safe point discards the unfinished state (as in pair_heuristic.h).
      if (Termination::cancel_requested()) return;
      samples_of_view[v] = gather_visible(frustum_filter(poses[v]));
      progress.update(++gathered);
    });
    progress.finish_if_shown();
    store_.build(static_cast<std::uint32_t>(n), samples_of_view, [&](std::size_t v) {
      return observation_rays(poses[v].position, samples_of_view[v], static_cast<std::uint32_t>(v));
    });
    h_.assign(n, 0.0f);
    scene().heuristic->sample_values(store_.view(), {}, h_);
  });
  view_samples_ = std::move(samples_of_view);
  objective_ = 0.0;
  num_unseen_ = 0;
  num_open_ = 0;
  open_in_cell_.assign(grid_->num_cells(), 0);
  for (std::uint32_t s = 0; s < n; ++s) {
    objective_ += sample_cost(h_[s], store_.count(s), objective_params_);
    num_unseen_ += store_.count(s) == 0;
    if (h_[s] < objective_params_.h_max) ++open_in_cell_[cell_of_[s]], ++num_open_;
  }
  moving_cache_.clear();
  build_ns_ += now_ns() - t0;
}

void CpuBackend::activate_one(std::uint32_t id, const ViewPose& pose) {
  const auto t0 = now_ns();
  arena_->execute([&] {
    std::vector<std::uint32_t> samples = gather_visible(frustum_filter(pose));
    const std::vector<ObservationRay> rays = observation_rays(pose.position, samples, id);
    const std::vector<double> old_cost = costs(samples);
    const std::vector<float> delta_h = h_changes(samples, rays);  // pairs with the rays already there
    for (std::uint32_t s : samples) num_unseen_ -= store_.count(s) == 0;
    store_.add(samples, rays);
    apply_h_changes(samples, delta_h, 1.0f, old_cost);
    view_samples_[id] = std::move(samples);
  });
  moving_cache_.clear();
  ++activations_;
  update_ns_ += now_ns() - t0;
}

void CpuBackend::deactivate_one(std::uint32_t id) {
  const auto t0 = now_ns();
  std::vector<std::uint32_t>& samples = view_samples_[id];
  arena_->execute([&] {
    const std::vector<double> old_cost = costs(samples);
    const std::vector<float> delta_h = h_changes(samples, store_.rays_of(samples, id));
    store_.remove(samples, id);
    for (std::uint32_t s : samples) num_unseen_ += store_.count(s) == 0;
    apply_h_changes(samples, delta_h, -1.0f, old_cost);
  });
  std::vector<std::uint32_t>().swap(samples);
  moving_cache_.clear();
  ++deactivations_;
  update_ns_ += now_ns() - t0;
}

void CpuBackend::deactivate_rays(std::span<const std::uint32_t> ids) {
  for (std::uint32_t id : ids) deactivate_one(id);
}

void CpuBackend::activate_rays(std::span<const std::uint32_t> ids) {
  view_samples_.resize(num_views());
  for (std::uint32_t id : ids) activate_one(id, view(id));
}

CpuBackend::MovingView CpuBackend::prepare_moving_view(std::uint32_t id) const {
  MovingView m;
  m.id = id;
  const std::vector<std::uint32_t>& samples = view_samples_[id];
  const std::vector<float> delta_h = h_changes(samples, store_.rays_of(samples, id));
  if (!std::is_sorted(samples.begin(), samples.end()))  // MovingCursor searches them
    throw Error("cpu backend: view " + std::to_string(id) + "'s samples are not in ascending order (a bug)");
  m.samples = samples;
  m.h_without.resize(samples.size());
  m.opens_cell.assign(grid_->num_cells(), 0);
  const float h_max = objective_params_.h_max;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const std::uint32_t s = samples[k];
    m.h_without[k] = state_without_view(h_[s], store_.count(s), delta_h[k]).h;  // as deactivate_one
    if (sample_is_open(m.h_without[k], h_max)) m.opens_cell[cell_of_[s]] = 1;
  }
  return m;
}

CandidateResult CpuBackend::evaluate_one(const CandidateQuery& q, const MovingView* moving) const {
  ViewPose fixed;
  fixed.position = q.position;
  fixed.yaw_deg = q.yaw_deg;
  fixed.pitch_deg = q.pitch_deg;
  // Searched: only directions that some frustum within the pitch range can contain.
  Filter f = frustum_filter(fixed);
  if (q.search_orientation) f.region = search_band();
  f.only_open = true;
  f.moving = moving;
  const std::vector<std::uint32_t> ids = gather_visible(f);

  std::vector<RayGainQuery> queries(ids.size());
  const float c[3] = {f.centre.x(), f.centre.y(), f.centre.z()};
  std::vector<float> dx(ids.size()), dy(ids.size()), dz(ids.size()), gain(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const std::uint32_t s = ids[k];
    const float p[3] = {px_[s], py_[s], pz_[s]}, n[3] = {nx_[s], ny_[s], nz_[s]};
    queries[k].sample = s;
    // A moving view's candidate carries its id: ray_gains then skips the view's present ray.
    queries[k].ray = make_observation_ray(p, n, c, moving ? moving->id : kCandidateView);
    const float inv = 1.0f / queries[k].ray.distance_m;
    dx[k] = (p[0] - c[0]) * inv, dy[k] = (p[1] - c[1]) * inv, dz[k] = (p[2] - c[2]) * inv;
  }
  scene().heuristic->ray_gains(store_.view(), queries, gain);
  MovingCursor without_moving(moving);  // (ids ascend: gather_visible keeps the samples' order)
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const std::uint32_t s = ids[k];
    SampleState state{h_[s], store_.count(s)};
    if (const float* without = without_moving.find(s)) state = {*without, state.count - 1};
    gain[k] = addition_gain(state.h, state.count, gain[k], objective_params_);
  }
  const GainDirections dirs{dx, dy, dz, gain};
  const OrientationChoice choice =
      q.search_orientation ? orientation_search().search(dirs) : orientation_search().evaluate(q.yaw_deg, q.pitch_deg, dirs);
  CandidateResult result;
  result.pose.position = q.position;
  result.pose.yaw_deg = choice.yaw_deg;
  result.pose.pitch_deg = choice.pitch_deg;
  result.delta_objective = -choice.gain;
  result.visible_samples = choice.count;
  return result;
}

void CpuBackend::evaluate(std::span<const CandidateQuery> queries, std::span<CandidateResult> results) {
  const auto t0 = now_ns();
  arena_->execute([&] {
    // Each moving view's samples and h without it, once until the state changes.
    std::vector<std::uint32_t> missing;
    for (const CandidateQuery& q : queries) {
      if (q.moving_view != kNoView && !moving_cache_.count(q.moving_view)) missing.push_back(q.moving_view);
    }
    std::sort(missing.begin(), missing.end());
    missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
    std::vector<MovingView> prepared(missing.size());
    tbb::parallel_for(std::size_t(0), missing.size(),
                      [&](std::size_t i) { prepared[i] = prepare_moving_view(missing[i]); });
    for (std::size_t i = 0; i < missing.size(); ++i) moving_cache_[missing[i]] = std::move(prepared[i]);
    auto moving_of = [&](const CandidateQuery& q) -> const MovingView* {
      return q.moving_view == kNoView ? nullptr : &moving_cache_.at(q.moving_view);
    };
    tbb::parallel_for(std::size_t(0), queries.size(),
                      [&](std::size_t k) { results[k] = evaluate_one(queries[k], moving_of(queries[k])); });
  });
  candidates_.fetch_add(queries.size(), std::memory_order_relaxed);
  candidate_ns_.fetch_add(now_ns() - t0, std::memory_order_relaxed);
}

double CpuBackend::view_removal_delta(std::uint32_t id) {
  const std::vector<std::uint32_t>& samples = view_samples_[id];
  double delta = 0.0;
  arena_->execute([&] {
    // The view's pair terms (ray_gains skips the view's own ray in each list).
    const std::vector<float> dh = h_changes(samples, observation_rays(view(id).position, samples, id));
    for (std::size_t k = 0; k < dh.size(); ++k) {
      const std::uint32_t s = samples[k];
      delta += removal_change(h_[s], store_.count(s), dh[k], objective_params_);
    }
  });
  return delta;
}

ProgressFigures CpuBackend::progress() const {
  require_setup("progress");
  const std::size_t n = px_.size();
  return {objective_, num_unseen_, n ? static_cast<double>(n - num_open_) / static_cast<double>(n) : 0.0};
}

EngineFigures CpuBackend::figures() const {
  require_setup("figures");
  EngineFigures f = compute_figures(h_, store_.counts(), objective_params_);
  for (std::uint32_t v = 0; v < num_views(); ++v) f.num_active_views += is_active(v);
  f.num_observation_rays = store_.num_rays();
  f.observation_bytes = store_.ray_bytes();
  return f;
}

std::vector<float> CpuBackend::sample_values() const {
  require_setup("sample_values");
  std::vector<float> out(h_.size());
  for (std::size_t k = 0; k < h_.size(); ++k) out[external_of_[k]] = h_[k];
  return out;
}

std::vector<std::uint32_t> CpuBackend::observation_counts() const {
  require_setup("observation_counts");
  std::vector<std::uint32_t> out(h_.size());
  for (std::size_t k = 0; k < h_.size(); ++k) out[external_of_[k]] = store_.count(static_cast<std::uint32_t>(k));
  return out;
}

std::vector<std::uint32_t> CpuBackend::visible_samples(const ViewPose& pose) {
  require_setup("visible_samples");
  std::vector<std::uint32_t> ids;
  arena_->execute([&] { ids = gather_visible(frustum_filter(pose)); });
  for (auto& s : ids) s = external_of_[s];
  std::sort(ids.begin(), ids.end());
  return ids;
}

void CpuBackend::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
  require_setup("intersect");
  if (rays.size() != hits.size()) throw Error("cpu backend: intersect: rays and hits differ in length");
  arena_->execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 1024), [&](const auto& r) {
      for (std::size_t k = r.begin(); k < r.end(); ++k) hits[k] = embree_->intersect(rays[k]);
    });
  });
}

nlohmann::json CpuBackend::statistics() const {
  nlohmann::json j;
  j["rays_cast"] = rays_cast_.load();
  j["candidates_evaluated"] = candidates_.load();
  j["candidate_seconds"] = candidate_ns_.load() * 1e-9;
  j["candidates_per_second"] = candidate_ns_.load() ? candidates_.load() / (candidate_ns_.load() * 1e-9) : 0.0;
  j["activations"] = activations_;
  j["deactivations"] = deactivations_;
  j["update_seconds"] = update_ns_ * 1e-9;
  j["set_views_seconds"] = build_ns_ * 1e-9;
  j["observation_rays"] = store_.num_rays();
  j["observation_ray_bytes"] = store_.ray_bytes();
  j["observation_index_bytes"] = store_.index_bytes();
  std::size_t view_bytes = 0;
  for (const auto& v : view_samples_) view_bytes += v.capacity() * sizeof(std::uint32_t);
  j["view_sample_bytes"] = view_bytes;
  j["bytes_per_observation_ray"] = store_.num_rays() ? double(store_.ray_bytes()) / store_.num_rays() : 0.0;
  j["list_relocations"] = store_.relocations();
  j["list_compactions"] = store_.compactions();
  return j;
}

}  // namespace reconplan::cpu

RECONPLAN_EXPORT_PLUGIN(reconplan::Backend, reconplan::cpu::CpuBackend, "cpu",
                        "Reconstructability engine on the CPU: Embree 3 (robust) visibility, TBB, incremental lists")
