// The renderer: a pixel's ray hits the expected surface point, its grey value is the shaded noise
// texture there, and texture and images are reproducible.
#include <gtest/gtest.h>

#include "reconplan/benchmark/render_backend.h"
#include "reconplan/benchmark/scene_renderer.h"
#include "reconplan/util/error.h"
#include "test_meshes.h"

namespace reconplan {
namespace {

const PluginRegistry& registry() {
  static const PluginRegistry r = PluginRegistry::discover();
  return r;
}

Camera small_camera() {
  Camera c;
  c.width_px = 64;
  c.height_px = 48;
  c.sensor_width_mm = 23.5;
  c.sensor_height_mm = 23.5 * 48 / 64;
  c.focal_length_mm = 30;
  return c;
}

class Renderer : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!registry().find(PluginKind::Backend, "cpu") || !registry().find(PluginKind::Heuristic, "smith2018")) {
      GTEST_SKIP() << "the cpu backend or smith2018 heuristic plugin is not built";
    }
    TriangleMesh mesh = test::ground_quad(50.0f);
    append_mesh(mesh, test::box_mesh({5, 5, 0}, {9, 9, 6}, false));
    caster = make_render_backend(registry(), std::move(mesh), small_camera());
  }
  std::unique_ptr<RenderBackend> caster;
};

TEST_F(Renderer, PixelRayHitsTheExpectedGroundPointWithTheShadedTexture) {
  const Camera camera = small_camera();
  ViewPose pose;
  pose.position = Vec3d(-3.0, 2.0, 20.0);
  pose.pitch_deg = -90.0;
  RenderOptions options;
  const SceneRenderer renderer(caster->backend, caster->mesh, options);

  const int column = 10, row = 7;
  const Ray ray = pixel_ray(camera, pose, column, row);
  // Nadir, yaw 0 (north): image x is east, image y (down) is south.
  const double f = camera.focal_length_px();
  const Vec3d expected(pose.position.x() + 20.0 * (column + 0.5 - 32.0) / f,
                       pose.position.y() - 20.0 * (row + 0.5 - 24.0) / f, 0.0);
  Hit hit;
  caster->backend->intersect({&ray, 1}, {&hit, 1});
  ASSERT_TRUE(hit.hit());
  const Vec3d point = (ray.origin + hit.t * ray.direction).cast<double>();
  EXPECT_LT((point - expected).norm(), 1e-4);

  const double lambert = options.sun_direction.normalized().z();
  const double grey = (0.1 + 0.9 * renderer.texture().value(expected)) * (options.ambient + (1 - options.ambient) * lambert);
  const Image8 image = renderer.render(camera, pose);
  ASSERT_EQ(image.pixels.size(), 64u * 48u);
  EXPECT_NEAR(image.pixels[static_cast<std::size_t>(row) * 64 + column], grey * 255.0, 1.01);
}

TEST_F(Renderer, ImagesAreReproducibleAndTextured) {
  const Camera camera = small_camera();
  ViewPose pose;
  pose.position = Vec3d(0.0, -10.0, 12.0);
  pose.pitch_deg = -45.0;
  const SceneRenderer a(caster->backend, caster->mesh, RenderOptions{});
  const SceneRenderer b(caster->backend, caster->mesh, RenderOptions{});
  const Image8 first = a.render(camera, pose);
  EXPECT_EQ(first.pixels, b.render(camera, pose).pixels);
  // Rich texture: many distinct grey values.
  std::vector<bool> seen(256, false);
  for (std::uint8_t p : first.pixels) seen[p] = true;
  EXPECT_GT(std::count(seen.begin(), seen.end(), true), 60);
}

TEST(NoiseTexture, IsReproducibleSeededAndBounded) {
  const NoiseTexture a(NoiseTextureOptions{}), b(NoiseTextureOptions{});
  NoiseTextureOptions other;
  other.seed = 2;
  const NoiseTexture c(other);
  int differ = 0;
  for (int i = 0; i < 200; ++i) {
    const Vec3d p(0.37 * i - 20.0, 0.11 * i * i - 3.0, 0.05 * i);
    const double v = a.value(p);
    EXPECT_EQ(v, b.value(p));
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
    differ += std::abs(v - c.value(p)) > 1e-3;
  }
  EXPECT_GT(differ, 150);
  // Continuous: a millimetre away the value barely changes.
  EXPECT_NEAR(a.value({1.0, 2.0, 3.0}), a.value({1.001, 2.0, 3.0}), 0.02);
  EXPECT_THROW(NoiseTexture(NoiseTextureOptions{0.0}), ConfigError);
}

TEST(ScaledCamera, KeepsTheFieldOfViewAndRejectsBadScales) {
  Camera c;
  const Camera s = scaled_camera(c, 0.25);
  EXPECT_EQ(s.width_px, 1500);
  EXPECT_EQ(s.height_px, 1000);
  EXPECT_NEAR(s.horizontal_fov_rad(), c.horizontal_fov_rad(), 1e-12);
  EXPECT_THROW(scaled_camera(c, 0.0), ConfigError);
  EXPECT_THROW(scaled_camera(c, 1.5), ConfigError);
  EXPECT_THROW(scaled_camera(c, 0.001), ConfigError);
}

}  // namespace
}  // namespace reconplan
