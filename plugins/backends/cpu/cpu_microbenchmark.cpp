// CpuBackend::microbenchmark: the engine's visibility pipeline (range query, facing, frustum,
// coherent occlusion streams) against raw rtcOccluded1 on exactly the rays the engine casts.
#include <algorithm>
#include <chrono>

#include <tbb/parallel_for.h>

#include "cpu_backend.h"

namespace reconplan::cpu {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

nlohmann::json CpuBackend::microbenchmark(const nlohmann::json& request) {
  require_setup("microbenchmark");
  const int repetitions = request.is_object() ? std::max(1, request.value("repetitions", 1)) : 1;
  std::vector<ViewPose> poses;
  for (std::uint32_t v = 0; v < num_views(); ++v) {
    if (is_active(v)) poses.push_back(view(v));
  }
  nlohmann::json out;
  out["views"] = poses.size();
  if (poses.empty()) return out;

  // 1. The engine's visibility of every active view, as set_views computes it.
  std::uint64_t engine_rays = 0, engine_visible = 0;
  double engine_s = 0.0;
  for (int rep = 0; rep < repetitions; ++rep) {
    std::vector<std::size_t> visible(poses.size());
    const std::uint64_t before = rays_cast_.load();
    const auto t0 = std::chrono::steady_clock::now();
    arena_->execute([&] {
      tbb::parallel_for(std::size_t(0), poses.size(),
                        [&](std::size_t v) { visible[v] = gather_visible(frustum_filter(poses[v])).size(); });
    });
    engine_s += seconds_since(t0);
    engine_rays += rays_cast_.load() - before;
    engine_visible = 0;
    for (auto n : visible) engine_visible += n;
  }

  // 2. The same rays, collected once, then cast one by one with rtcOccluded1 and as streams.
  std::vector<std::vector<RTCRay>> rays(poses.size());
  arena_->execute([&] {
    tbb::parallel_for(std::size_t(0), poses.size(),
                      [&](std::size_t v) { gather_visible(frustum_filter(poses[v]), &rays[v]); });
  });
  std::uint64_t total = 0;
  for (const auto& r : rays) total += r.size();
  auto time_raw = [&](bool single, std::uint64_t& unoccluded) {
    double s = 0.0;
    for (int rep = 0; rep < repetitions; ++rep) {
      std::vector<std::vector<RTCRay>> work = rays;
      const auto t0 = std::chrono::steady_clock::now();
      arena_->execute([&] {
        tbb::parallel_for(std::size_t(0), work.size(), [&](std::size_t v) {
          auto& r = work[v];
          if (single) {
            embree_->occluded_single(r.data(), r.size());
          } else {
            for (std::size_t b = 0; b < r.size(); b += 2048) {
              embree_->occluded_stream(r.data() + b, std::min<std::size_t>(2048, r.size() - b));
            }
          }
        });
      });
      s += seconds_since(t0);
      unoccluded = 0;
      for (const auto& r : work) {
        for (const auto& ray : r) unoccluded += !ray_occluded(ray);
      }
    }
    return s;
  };
  std::uint64_t single_visible = 0, stream_visible = 0;
  const double single_s = time_raw(true, single_visible);
  const double stream_s = time_raw(false, stream_visible);

  out["rays"] = total;
  out["repetitions"] = repetitions;
  out["engine_seconds"] = engine_s;
  out["engine_rays_per_s"] = engine_s > 0 ? engine_rays / engine_s : 0.0;
  out["engine_visible"] = engine_visible;
  out["raw_rtcOccluded1_seconds"] = single_s;
  out["raw_rays_per_s"] = single_s > 0 ? total * repetitions / single_s : 0.0;
  out["raw_rtcOccluded1_visible"] = single_visible;
  out["raw_stream_rays_per_s"] = stream_s > 0 ? total * repetitions / stream_s : 0.0;
  out["engine_fraction_of_raw"] =
      single_s > 0 && engine_s > 0 ? (engine_rays / engine_s) / (total * repetitions / single_s) : 0.0;
  out["threads"] = arena_->max_concurrency();
  return out;
}

}  // namespace reconplan::cpu
