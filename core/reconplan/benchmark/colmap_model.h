#pragma once
// The COLMAP text model (cameras.txt, images.txt, points3D.txt) of rendered benchmark images with
// their known poses, for `colmap point_triangulator` (docs/benchmark.md). The text comes from the
// mission module's COLMAP writer (mission_formats.h); only the image names differ: the renderer
// writes PNG files named by rendered_image_name.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "reconplan/camera/camera.h"
#include "reconplan/camera/view_pose.h"

namespace reconplan {

/// "view_00042.png": the file name of the rendered image of view 42 (the numbering of the COLMAP writer).
std::string rendered_image_name(std::size_t view);

/// Writes the three files into `dir` (created if needed), images in view order with IMAGE_ID = index + 1.
void write_colmap_model(const std::filesystem::path& dir, const Camera& camera, std::span<const ViewPose> views);

struct ColmapImageCenter {
  std::string name;
  Vec3d center = Vec3d::Zero();   ///< camera centre −Rᵀt in the model's frame
};
/// The camera centres of a COLMAP images.txt (e.g. of a reconstruction by `colmap mapper`).
/// Throws InputError naming the file and line for malformed lines.
std::vector<ColmapImageCenter> read_colmap_image_centers(const std::filesystem::path& images_txt);
/// The view index of a rendered image name ("view_00042.png" → 42); -1 if it is not one.
long rendered_image_index(const std::string& name);

}  // namespace reconplan
