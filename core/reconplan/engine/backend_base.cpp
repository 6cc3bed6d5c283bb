#include "reconplan/engine/backend_base.h"

#include <cmath>
#include <numbers>

#include "reconplan/engine/heuristic.h"
#include "reconplan/engine/view_transition_checks.h"
#include "reconplan/util/error.h"

namespace reconplan {

std::string BackendBase::prefix(const char* what) const { return specs().name + " backend: " + what; }

void BackendBase::require_setup(const char* what) const {
  if (!ready_) throw Error(prefix(what) + " called before setup() (a caller bug)");
}

void BackendBase::check_id(std::uint32_t id, const char* what) const {
  if (id >= views_.size()) {
    throw Error(prefix(what) + ": view id " + std::to_string(id) + " does not exist (" + std::to_string(views_.size()) +
                " views)");
  }
}

void BackendBase::check_scene(const EngineScene& scene) const {
  if (!scene.proxy || !scene.samples || !scene.heuristic) {
    throw Error(prefix("setup() needs a proxy, samples and a heuristic (a caller bug)"));
  }
  const SampleSet& samples = *scene.samples;
  if (samples.normals.size() != samples.size()) {
    throw InputError(prefix("") + std::to_string(samples.size()) + " samples but " +
                     std::to_string(samples.normals.size()) + " normals");
  }
  if (samples.size() >= 0xFFFFFFF0u) throw InputError(prefix("more than 4 billion samples"));
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Vec3f& p = samples.positions[s];
    const Vec3f& n = samples.normals[s];
    if (!p.allFinite() || !n.allFinite() || std::abs(n.norm() - 1.0f) > 1e-3f) {
      throw InputError(prefix("sample ") + std::to_string(s) + " has a non-finite position or a normal that is not unit");
    }
  }
  scene.camera.check();
  const EngineOptions& o = scene.options;
  if (!(o.max_observation_angle_deg > 0.0 && o.max_observation_angle_deg <= 90.0)) {
    throw ConfigError("engine.max_observation_angle_deg = " + std::to_string(o.max_observation_angle_deg) +
                      " must lie in (0, 90]");
  }
  if (!(o.objective.h_max > 0.0f) || !(o.objective.lambda >= 0.0f)) {
    throw ConfigError("engine.h_max must be > 0 and engine.lambda >= 0");
  }
  if (o.threads < 0) throw ConfigError("engine.threads must be >= 0 (0 = all hardware threads)");
  if (!(static_cast<float>(scene.heuristic->max_distance_m()) > 0.0f)) {
    throw ConfigError("heuristic: d_max must be positive");
  }
  validate_mesh(*scene.proxy, "proxy mesh");
}

void BackendBase::setup(const EngineScene& scene) {
  check_scene(scene);
  const EngineOptions& o = scene.options;
  VisibilityLimits limits;
  limits.max_distance_m = static_cast<float>(scene.heuristic->max_distance_m());
  limits.cos_max_angle = static_cast<float>(std::cos(o.max_observation_angle_deg * (std::numbers::pi / 180.0)));
  limits.frustum = frustum_shape(scene.camera, o.fov_margin_deg);
  OrientationSearchSettings search;
  search.frustum = limits.frustum;
  search.min_pitch_deg = o.min_pitch_deg;
  search.max_pitch_deg = o.max_pitch_deg;
  search.resolution_deg = o.orientation_resolution_deg;
  search.subdivisions = o.histogram_subdivisions;
  auto orientation = std::make_unique<OrientationSearch>(search);

  ready_ = false;
  views_.clear();
  scene_ = scene;
  limits_ = limits;
  search_band_ = elevation_band(o.min_pitch_deg, o.max_pitch_deg, frustum_half_diagonal_rad(limits.frustum));
  search_ = std::move(orientation);
  prepare_scene(scene);
  ready_ = true;
  rebuild_views(0);
}

void BackendBase::set_views(std::span<const ViewPose> poses) {
  require_setup("set_views");
  if (poses.size() >= kNoView - 1) throw Error(prefix("set_views: too many views"));
  const std::size_t previous = views_.size();
  views_.assign(poses.size(), ViewRecord{});
  for (std::size_t v = 0; v < poses.size(); ++v) views_[v].pose = poses[v];
  rebuild_views(previous);
  for (ViewRecord& v : views_) v.active = true;
}

std::uint32_t BackendBase::add_view(const ViewPose& pose) {
  require_setup("add_view");
  if (views_.size() >= kNoView - 1) throw Error(prefix("add_view: too many views"));
  const auto id = static_cast<std::uint32_t>(views_.size());
  views_.push_back({pose, false});
  activate_rays({&id, 1});
  views_[id].active = true;
  return id;
}

ViewPose BackendBase::view(std::uint32_t id) const {
  check_id(id, "view");
  return views_[id].pose;
}

bool BackendBase::is_active(std::uint32_t id) const {
  check_id(id, "is_active");
  return views_[id].active;
}

void BackendBase::deactivate_views(std::span<const std::uint32_t> ids) {
  require_setup("deactivate_views");
  const std::string name = specs().name;
  check_view_transition(name.c_str(), "deactivate_views", ids, views_.size(), true,
                        [&](std::uint32_t id) { return views_[id].active; });
  if (ids.empty()) return;
  deactivate_rays(ids);
  for (std::uint32_t id : ids) views_[id].active = false;
}

void BackendBase::activate_views(std::span<const std::uint32_t> ids, std::span<const ViewPose> poses) {
  require_setup("activate_views");
  const std::string name = specs().name;
  check_pose_count(name.c_str(), "activate_views", ids.size(), poses.size());
  check_view_transition(name.c_str(), "activate_views", ids, views_.size(), false,
                        [&](std::uint32_t id) { return views_[id].active; });
  if (ids.empty()) return;
  for (std::size_t k = 0; k < ids.size(); ++k) views_[ids[k]].pose = poses[k];
  activate_rays(ids);
  for (std::uint32_t id : ids) views_[id].active = true;
}

void BackendBase::move_views(std::span<const std::uint32_t> ids, std::span<const ViewPose> poses) {
  require_setup("move_views");
  const std::string name = specs().name;
  check_pose_count(name.c_str(), "move_views", ids.size(), poses.size());
  check_view_transition(name.c_str(), "move_views", ids, views_.size(), true,
                        [&](std::uint32_t id) { return views_[id].active; });
  if (ids.empty()) return;
  for (std::size_t k = 0; k < ids.size(); ++k) views_[ids[k]].pose = poses[k];
  move_rays(ids);
}

void BackendBase::evaluate_candidates(std::span<const CandidateQuery> queries, std::span<CandidateResult> results) {
  require_setup("evaluate_candidates");
  const std::string name = specs().name;
  check_candidate_queries(name.c_str(), queries, results.size(), views_.size(),
                          [&](std::uint32_t id) { return views_[id].active; });
  evaluate(queries, results);
}

double BackendBase::removal_delta(std::uint32_t id) {
  require_setup("removal_delta");
  check_id(id, "removal_delta");
  if (!views_[id].active) throw Error(prefix("removal_delta: view ") + std::to_string(id) + " is not active");
  return view_removal_delta(id);
}

}  // namespace reconplan
