#pragma once
// What every backend shares, written once: the view table (poses, active flags, stable ids), the
// checks of every call's arguments and of the scene, and the scene's derived settings (visibility
// limits, the orientation search). A backend derives from BackendBase and implements only what is
// its own: building its structures (prepare_scene), adding and removing views' rays
// (activate_rays, deactivate_rays, rebuild_views), candidate evaluation, ray casting, memory.
//
// The base calls a hook only after the call's arguments passed every check, so a rejected call
// changes nothing. Hooks read poses from the table (view(id)); during activate_rays and move_rays
// the table already holds the new poses, and the active flags change once the hook returns.
#include <memory>

#include "reconplan/engine/backend.h"
#include "reconplan/engine/orientation_search.h"
#include "reconplan/engine/visibility_rule.h"

namespace reconplan {

class BackendBase : public Backend {
 public:
  void setup(const EngineScene& scene) final;

  void set_views(std::span<const ViewPose> poses) final;
  std::uint32_t add_view(const ViewPose& pose) final;
  std::size_t num_views() const final { return views_.size(); }
  ViewPose view(std::uint32_t id) const final;
  bool is_active(std::uint32_t id) const final;
  void deactivate_views(std::span<const std::uint32_t> ids) final;
  void activate_views(std::span<const std::uint32_t> ids, std::span<const ViewPose> poses) final;
  void move_views(std::span<const std::uint32_t> ids, std::span<const ViewPose> poses) final;

  void evaluate_candidates(std::span<const CandidateQuery> queries, std::span<CandidateResult> results) final;
  double removal_delta(std::uint32_t id) final;

 protected:
  /// Builds the backend's structures for a scene that passed the common checks (scene() and the
  /// derived settings below are set). Throws DeviceError / InputError / ConfigError.
  virtual void prepare_scene(const EngineScene& scene) = 0;
  /// set_views: the table holds the new views (inactive until this returns); `previous_views` is
  /// how many the replaced table had (their rays are to go).
  virtual void rebuild_views(std::size_t previous_views) = 0;
  /// Adds the rays of inactive views (add_view, activate_views).
  virtual void activate_rays(std::span<const std::uint32_t> ids) = 0;
  /// Removes the rays of active views.
  virtual void deactivate_rays(std::span<const std::uint32_t> ids) = 0;
  /// Moves active views to the poses the table now holds; by default their rays go and come back.
  virtual void move_rays(std::span<const std::uint32_t> ids) {
    deactivate_rays(ids);
    activate_rays(ids);
  }
  virtual void evaluate(std::span<const CandidateQuery> queries, std::span<CandidateResult> results) = 0;
  /// ΔO of deactivating an active view.
  virtual double view_removal_delta(std::uint32_t id) = 0;

  /// For a backend with no scene to set up (a test double): calls are accepted without setup().
  void accept_calls_without_setup() { ready_ = true; }
  /// Throws Error "<name> backend: <what> called before setup()" unless set up.
  void require_setup(const char* what) const;
  /// Throws Error if `id` names no view.
  void check_id(std::uint32_t id, const char* what) const;

  const EngineScene& scene() const { return scene_; }
  const VisibilityLimits& limits() const { return limits_; }
  /// The orientation search's elevation band (engine/visibility_rule.h).
  const ViewRegion& search_band() const { return search_band_; }
  const OrientationSearch& orientation_search() const { return *search_; }

 private:
  struct ViewRecord {
    ViewPose pose;
    bool active = false;
  };
  /// The checks of setup() every backend makes (throws Error / InputError / ConfigError).
  void check_scene(const EngineScene& scene) const;
  std::string prefix(const char* what) const;

  std::vector<ViewRecord> views_;
  bool ready_ = false;
  EngineScene scene_;
  VisibilityLimits limits_;
  ViewRegion search_band_;
  std::unique_ptr<OrientationSearch> search_;
};

}  // namespace reconplan
