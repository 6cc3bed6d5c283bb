#pragma once
// Renders images of a ground-truth mesh for the benchmark (paper §5.2): a pinhole camera (the
// config's, optionally scaled down), closest-hit ray casting through a Backend (its intersect()
// over the mesh given to it as `proxy`), the solid noise texture at the hit point and Lambert +
// ambient shading with a fixed sun. Pixels are independent, so images are identical for any
// thread count.
#include <cstdint>
#include <memory>

#include "reconplan/benchmark/noise_texture.h"
#include "reconplan/benchmark/png_writer.h"
#include "reconplan/camera/camera.h"
#include "reconplan/camera/view_pose.h"
#include "reconplan/engine/backend.h"

namespace reconplan {

struct RenderOptions {
  double scale = 1.0;                        ///< image size relative to the camera's (0 < scale <= 1)
  NoiseTextureOptions texture;
  Vec3d sun_direction = Vec3d(0.3, -0.5, 1.0);  ///< towards the sun (normalised internally)
  double ambient = 0.35;                     ///< share of light that reaches every surface
  std::uint8_t background = 0;               ///< grey value of rays that hit nothing (sky)
};

/// The camera of the rendered images: resolution and focal length scaled, field of view kept.
/// Throws ConfigError for a scale outside (0, 1] or an image smaller than 16 px.
Camera scaled_camera(const Camera& camera, double scale);

/// The ray through the centre of pixel (column, row) (COLMAP convention: the top-left pixel's
/// centre is at image coordinates (0.5, 0.5); principal point at the image centre).
Ray pixel_ray(const Camera& camera, const ViewPose& pose, int column, int row);

class SceneRenderer {
 public:
  /// `backend` is set up with the mesh to render as its proxy; `mesh` is the same mesh (for normals).
  SceneRenderer(std::shared_ptr<const Backend> backend, const TriangleMesh& mesh, const RenderOptions& options);

  /// Grey value of a hit (texture × shading) seen along `direction`; exposed for tests.
  double shade(const Hit& hit, const Vec3d& point, const Vec3f& direction) const;
  /// The image of `camera` (already scaled) at `pose`.
  Image8 render(const Camera& camera, const ViewPose& pose) const;
  const NoiseTexture& texture() const { return texture_; }

 private:
  std::shared_ptr<const Backend> backend_;
  const TriangleMesh& mesh_;
  RenderOptions options_;
  NoiseTexture texture_;
  Vec3d sun_;
};

}  // namespace reconplan
