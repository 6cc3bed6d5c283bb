#include "reconplan/benchmark/colmap_model.h"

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
    if (!(q.norm() > 0.5)) throw InputError(images_txt.string() + ":" + std::to_string(number) + ": invalid rotation");
    const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
    out.push_back({name, -(r.transpose() * Vec3d(tx, ty, tz))});
    expect_points = true;
  }
  return out;
}

long rendered_image_index(const std::string& name) {
  const std::string stem = std::filesystem::path(name).filename().stem().string();
  if (stem.rfind("view_", 0) != 0 || stem.size() == 5) return -1;
  const std::string digits = stem.substr(5);
  if (digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stol(digits);
}

}  // namespace reconplan
