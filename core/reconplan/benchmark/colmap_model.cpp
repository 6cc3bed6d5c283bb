#include "reconplan/benchmark/colmap_model.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <sstream>

#include "reconplan/mission/mission_formats.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream file(path);
  file << text;
  if (!file) throw InputError("cannot write '" + path.string() + "' (directory missing or disk full?)");
}

}  // namespace

std::string rendered_image_name(std::size_t view) {
  char name[32];
  std::snprintf(name, sizeof name, "view_%05zu.png", view);
  return name;
}

void write_colmap_model(const std::filesystem::path& dir, const Camera& camera, std::span<const ViewPose> views) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir)) {
    throw InputError("cannot create the COLMAP model directory '" + dir.string() + "': " + ec.message());
  }
  // The mission writer lists the views of a trajectory's flights: one flight visiting all in order.
  const std::vector<ViewPose> all(views.begin(), views.end());
  Trajectory trajectory;
  trajectory.flights.resize(1);
  trajectory.flights[0].views.resize(all.size());
  std::iota(trajectory.flights[0].views.begin(), trajectory.flights[0].views.end(), 0u);
  const MissionContext context{.views = all, .trajectory = trajectory, .camera = camera};
  const std::string images = colmap_images_txt(context, ".png");  // the rendered images are PNG files
  write_text(dir / "cameras.txt", colmap_cameras_txt(camera));
  write_text(dir / "images.txt", images);
  write_text(dir / "points3D.txt", colmap_points3d_txt());
}

std::vector<ColmapImageCenter> read_colmap_image_centers(const std::filesystem::path& images_txt) {
  std::ifstream in(images_txt);
  if (!in) throw InputError("cannot read the COLMAP image list '" + images_txt.string() + "'");
  std::vector<ColmapImageCenter> out;
  std::string line;
  int number = 0;
  bool expect_points = false;  // every image line is followed by its line of 2D points
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line[0] == '#') continue;
    if (expect_points) {
      expect_points = false;
      continue;
    }
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    long id = 0, camera = 0;
    double qw, qx, qy, qz, tx, ty, tz;
    std::string name;
    if (!(fields >> id >> qw >> qx >> qy >> qz >> tx >> ty >> tz >> camera >> name)) {
      throw InputError(images_txt.string() + ":" + std::to_string(number) +
                       ": expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME");
    }
    const Eigen::Quaterniond q(qw, qx, qy, qz);
    // COLMAP writes unit quaternions; anything that cannot be normalized (zero, or so large that
    // its norm overflows) is no rotation.
    if (!(q.norm() > 0.5 && std::isfinite(q.norm())))
      throw InputError(images_txt.string() + ":" + std::to_string(number) + ": invalid rotation");
    const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
    const Vec3d center = -(r.transpose() * Vec3d(tx, ty, tz));
    // As in the other readers: beyond 1e8 m is no camera of a survey, and an infinite centre would
    // turn the alignment to the ground truth into NaNs that look like figures.
    if (!(center.cwiseAbs().maxCoeff() <= 1e8))
      throw InputError(images_txt.string() + ":" + std::to_string(number) +
                       ": the camera centre is beyond +-1e8 m (a corrupt translation)");
    out.push_back({name, center});
    expect_points = true;
  }
  return out;
}

long rendered_image_index(const std::string& name) {
  const std::string stem = std::filesystem::path(name).filename().stem().string();
  if (stem.rfind("view_", 0) != 0 || stem.size() == 5) return -1;
  const std::string digits = stem.substr(5);
  if (digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  // More digits than a long holds is no view of ours either (std::stol threw out_of_range here:
  // an "internal error" for a reconstruction with such an image name, found by fuzz_colmap_images).
  long index = -1;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  return error == std::errc() && end == digits.data() + digits.size() ? index : -1;
}

}  // namespace reconplan
