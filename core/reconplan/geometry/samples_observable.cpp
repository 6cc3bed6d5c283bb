#include "reconplan/geometry/samples_observable.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <atomic>
#include <cmath>
#include <numbers>

#include "reconplan/geometry/triangle_bvh.h"
#include "reconplan/util/progress.h"

namespace reconplan {
namespace {

constexpr double kOffsetM = 0.01;       // start of the rays in front of the surface
constexpr double kFreeDistanceM = 2.5;  // a ray this long without a hit reaches a place a drone may be (the default min distance)

/// The 17 ray directions in the frame of normal n.
std::array<Vec3d, 17> hemisphere_directions(const Vec3d& n) {
  const Vec3d axis = std::abs(n.x()) < 0.9 ? Vec3d::UnitX() : Vec3d::UnitY();
  const Vec3d u = axis.cross(n).normalized(), v = n.cross(u);
  std::array<Vec3d, 17> dirs;
  dirs[0] = n;
  std::size_t k = 1;
  for (const double polar_deg : {45.0, 80.0}) {
    const double polar = polar_deg * std::numbers::pi / 180.0;
    for (int a = 0; a < 8; ++a) {
      const double azimuth = a * std::numbers::pi / 4.0 + (polar_deg > 60 ? std::numbers::pi / 8.0 : 0.0);
      dirs[k++] = std::cos(polar) * n + std::sin(polar) * (std::cos(azimuth) * u + std::sin(azimuth) * v);
    }
  }
  return dirs;
}

}  // namespace

UnobservableSamples remove_unobservable_samples(SampleSet& samples, const TriangleMesh& occluders) {
  UnobservableSamples out;
  if (samples.empty() || occluders.empty()) return out;
  const TriangleBvh bvh(occluders);
  std::vector<Vec3f> normals(occluders.num_triangles());
  for (std::size_t t = 0; t < normals.size(); ++t) normals[t] = triangle_normal(occluders, t);
  enum class Ray { Free, Blocked, Inside };
  const auto trace = [&](const Vec3d& origin, const Vec3d& d) {
    const auto hit = bvh.intersect(origin, d);
    if (!hit) return d.z() >= 0.0 ? Ray::Free : Ray::Blocked;  // down and out: under the ground
    if (normals[hit->triangle].cast<double>().dot(d) > 0.0) return Ray::Inside;  // a back face
    return hit->t >= kFreeDistanceM ? Ray::Free : Ray::Blocked;
  };
  std::vector<std::uint8_t> keep(samples.size(), 1);
  Progress progress("observable samples", samples.size());
  std::atomic<std::uint64_t> done{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, samples.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Vec3d n = samples.normals[i].cast<double>().normalized();
      const Vec3d origin = samples.positions[i].cast<double>() + kOffsetM * n;
      bool observable = false;
      for (const Vec3d& d : hemisphere_directions(n)) {
        const Ray ray = trace(origin, d);
        if (ray == Ray::Inside) break;  // the sample lies inside other geometry
        if (ray == Ray::Free) {
          observable = true;
          break;
        }
      }
      keep[i] = observable ? 1 : 0;
    }
    progress.update(done += r.size());
  });
  progress.finish();
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (!keep[i]) out.removed_area_m2 += samples.areas[i];
  out.removed = retain_samples(samples, [&](std::size_t i) { return keep[i] != 0; });
  return out;
}

}  // namespace reconplan
