#pragma once
// The proxy mesh in Embree 3 (robust mode, so that rays through shared edges and vertices are not
// lost): occlusion tests for visibility and closest hits for rendering. Embree errors become
// DeviceError (no exception crosses Embree's C API: the error callback only records the message).
#include <cmath>
#include <cstdint>
#include <span>
#include <string>

#include <embree3/rtcore.h>

#include "reconplan/engine/backend.h"
#include "reconplan/engine/visibility_rule.h"
#include "reconplan/geometry/mesh.h"

namespace reconplan::cpu {

/// A segment from `origin` to origin + direction · t_far: occluded if any triangle lies on it.
struct Segment {
  float origin[3];
  float direction[3];
  float t_far;
};

class EmbreeScene {
 public:
  explicit EmbreeScene(const TriangleMesh& mesh);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// occluded[i] = 1 if segment i hits a triangle. Uses Embree's coherent ray streams (segments
  /// from one camera in a small region are coherent); call from any thread.
  void occluded_stream(RTCRay* rays, std::size_t n) const;
  /// One rtcOccluded1 per ray (the raw rate the benchmark compares against).
  void occluded_single(RTCRay* rays, std::size_t n) const;
  Hit intersect(const Ray& ray) const;

  std::string version() const;

 private:
  void check(const char* what) const;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

/// Fills an RTCRay for an occlusion test from `from` to `to`, stopping `epsilon` short of `to`.
inline void make_segment_ray(const float from[3], const float to[3], float epsilon_m, RTCRay& r) {
  r.org_x = from[0], r.org_y = from[1], r.org_z = from[2];
  r.dir_x = to[0] - from[0], r.dir_y = to[1] - from[1], r.dir_z = to[2] - from[2];
  const float len = std::sqrt(r.dir_x * r.dir_x + r.dir_y * r.dir_y + r.dir_z * r.dir_z);
  r.tnear = 0.0f;
  r.tfar = occlusion_segment_end(len, epsilon_m);
  r.time = 0.0f;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
}

/// After an occlusion query Embree sets tfar to −inf for occluded rays.
inline bool ray_occluded(const RTCRay& r) { return !(r.tfar >= 0.0f); }

}  // namespace reconplan::cpu
