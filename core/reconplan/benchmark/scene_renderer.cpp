#include "reconplan/benchmark/scene_renderer.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "reconplan/util/error.h"

namespace reconplan {

Camera scaled_camera(const Camera& camera, double scale) {
  if (!(scale > 0.0 && scale <= 1.0)) {
    throw ConfigError("render: --scale " + std::to_string(scale) + " must lie in (0, 1]");
  }
  Camera c = camera;
  c.width_px = static_cast<int>(std::lround(camera.width_px * scale));
  c.height_px = static_cast<int>(std::lround(camera.height_px * scale));
  if (c.width_px < 16 || c.height_px < 16) {
    throw ConfigError("render: --scale " + std::to_string(scale) + " gives " + std::to_string(c.width_px) + " x " +
                      std::to_string(c.height_px) + " px images; use a larger scale");
  }
  // Sensor and focal length in mm are kept: the field of view and the focal length in pixels
  // (per pixel of the new width) follow from them.
  return c;
}

Ray pixel_ray(const Camera& camera, const ViewPose& pose, int column, int row) {
  const double f = camera.focal_length_px();
  const Vec3d in_camera((column + 0.5 - 0.5 * camera.width_px) / f, (row + 0.5 - 0.5 * camera.height_px) / f, 1.0);
  const Vec3d direction = pose.world_from_cam().linear() * in_camera;
  Ray ray;
  ray.origin = pose.position.cast<float>();
  ray.direction = direction.normalized().cast<float>();
  return ray;
}

SceneRenderer::SceneRenderer(std::shared_ptr<const Backend> backend, const TriangleMesh& mesh,
                             const RenderOptions& options)
    : backend_(std::move(backend)), mesh_(mesh), options_(options), texture_(options.texture),
      sun_(options.sun_direction.normalized()) {
  if (!backend_) throw Error("SceneRenderer: no backend (a caller bug)");
  if (!(options.ambient >= 0.0 && options.ambient <= 1.0)) {
    throw ConfigError("render: ambient = " + std::to_string(options.ambient) + " must lie in [0, 1]");
  }
}

double SceneRenderer::shade(const Hit& hit, const Vec3d& point, const Vec3f& direction) const {
  Vec3d n = triangle_normal(mesh_, hit.triangle).cast<double>();
  if (n.dot(direction.cast<double>()) > 0.0) n = -n;  // the side facing the camera
  const double lambert = std::max(0.0, n.dot(sun_));
  const double light = options_.ambient + (1.0 - options_.ambient) * lambert;
  // Texture in [0.1, 1] so that no surface is black and features exist in the shadows too.
  return (0.1 + 0.9 * texture_.value(point)) * light;
}

Image8 SceneRenderer::render(const Camera& camera, const ViewPose& pose) const {
  Image8 image;
  image.width = camera.width_px;
  image.height = camera.height_px;
  image.channels = 1;
  image.pixels.assign(static_cast<std::size_t>(image.width) * image.height, options_.background);
  // One row per task: rays of a row are cast as one batch.
  tbb::parallel_for(0, image.height, [&](int row) {
    std::vector<Ray> rays(static_cast<std::size_t>(image.width));
    std::vector<Hit> hits(rays.size());
    for (int c = 0; c < image.width; ++c) rays[static_cast<std::size_t>(c)] = pixel_ray(camera, pose, c, row);
    backend_->intersect(rays, hits);
    for (int c = 0; c < image.width; ++c) {
      const Hit& hit = hits[static_cast<std::size_t>(c)];
      if (!hit.hit()) continue;
      const Ray& ray = rays[static_cast<std::size_t>(c)];
      const Vec3d point = (ray.origin + hit.t * ray.direction).cast<double>();
      const double grey = std::clamp(shade(hit, point, ray.direction), 0.0, 1.0);
      image.pixels[static_cast<std::size_t>(row) * image.width + c] = static_cast<std::uint8_t>(std::lround(grey * 255.0));
    }
  });
  return image;
}

}  // namespace reconplan
