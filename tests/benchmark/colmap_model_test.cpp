// read_colmap_image_centers: the camera centres of a COLMAP images.txt (evaluate-reconstruction).
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "reconplan/benchmark/colmap_model.h"
#include "reconplan/util/error.h"
#include "../io/temp_dir.h"

namespace reconplan {
namespace {

TEST(ColmapImages, CentresAreMinusRTransposeT) {
  test::TempDir dir;
  // COLMAP's convention (https://colmap.github.io/format.html): x_cam = R x_world + t, so the
  // centre is -Rᵀt. Worked by hand: identity and t = (1, 2, 3) → (-1, -2, -3); a 90° turn about
  // z (qw = qz = √½) maps world x to camera y, and t = (1, 0, 0) → centre (0, 1, 0).
  const double h = std::sqrt(0.5);
  const auto path = dir.write("images.txt",
                              "# Image list\n"
                              "1 1 0 0 0 1 2 3 1 view_00000.png\n"
                              "10.5 20.5 7\n"
                              "2 " +
                                  std::to_string(h) + " 0 0 " + std::to_string(h) +
                                  " 1 0 0 1 view_00001.png\n"
                                  "\n");
  const auto images = read_colmap_image_centers(path);
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0].name, "view_00000.png");
  EXPECT_LT((images[0].center - Vec3d(-1, -2, -3)).norm(), 1e-12);
  EXPECT_LT((images[1].center - Vec3d(0, 1, 0)).norm(), 1e-6);
}

TEST(ColmapImages, MalformedLinesAreInputErrorsWithTheLine) {
  test::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"1 1 0 0 0 1 2\n", ":1: expected IMAGE_ID"},
      {"# c\n1 0 0 0 0 1 2 3 1 a.png\n\n", ":2: invalid rotation"},
      {"1 1 0 0 0 1e300 0 0 1 a.png\n\n", ":1: the camera centre is beyond"},
      {"1 1e300 1e300 0 0 0 0 0 1 a.png\n\n", ":1: invalid rotation"},  // its norm overflows
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const auto path = dir.write("bad" + std::to_string(i) + ".txt", bad[i].first);
    try {
      read_colmap_image_centers(path);
      ADD_FAILURE() << "accepted: " << bad[i].first;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string() + bad[i].second), std::string::npos) << e.what();
    }
  }
}

TEST(ColmapImages, RenderedImageIndicesAndNamesThatAreNone) {
  EXPECT_EQ(rendered_image_index("view_00042.png"), 42);
  EXPECT_EQ(rendered_image_index("images/view_7.png"), 7);
  EXPECT_EQ(rendered_image_index("view_.png"), -1);
  EXPECT_EQ(rendered_image_index("view_12a.png"), -1);
  EXPECT_EQ(rendered_image_index("IMG_0042.JPG"), -1);
  EXPECT_EQ(rendered_image_index("view_000008118222222222222222222222222.png"), -1);  // beyond a long
}

}  // namespace
}  // namespace reconplan
