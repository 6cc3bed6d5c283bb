// The orientation search's tables on the device: OrientationSearch's own centres, kernels and
// icosphere tables (engine/orientation_search.h), uploaded, plus the yaw × pitch grid's rotations
// and axes precomputed on the host with the functions the cpu backend uses.
#include <cmath>
#include <numbers>

#include "orientation_tables.h"
#include "reconplan/camera/view_pose.h"

namespace reconplan::cuda {

DeviceOrientationTables::DeviceOrientationTables(const OrientationSearch& search) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const Icosphere& sphere = search.icosphere();
  const OrientationSearchSettings& settings = search.settings();

  std::vector<std::uint32_t> centre_vertex;
  std::vector<double> centre_yaw, centre_pitch, centre_axis;
  for (const OrientationSearch::Centre& c : search.centres()) {
    centre_vertex.push_back(c.vertex);
    centre_yaw.push_back(c.yaw_deg);
    centre_pitch.push_back(c.pitch_deg);
    for (int a = 0; a < 3; ++a) centre_axis.push_back(c.axis[a]);
  }

  const OrientationGrid& grid = search.grid();
  std::vector<float> grid_rotation;
  std::vector<double> grid_forward, pitch_cos;
  for (int j = 0; j < grid.num_pitch; ++j) {
    pitch_cos.push_back(std::cos(grid.pitch_deg(j) * kDeg));
    for (int i = 0; i < grid.num_yaw; ++i) {
      ViewPose pose;
      pose.yaw_deg = grid.yaw_deg(i);
      pose.pitch_deg = grid.pitch_deg(j);
      const CameraRotation r = camera_rotation(pose);
      grid_rotation.insert(grid_rotation.end(), {r.right[0], r.right[1], r.right[2], r.down[0], r.down[1], r.down[2],
                                                 r.forward[0], r.forward[1], r.forward[2]});
      const Vec3d f = pose.forward();
      grid_forward.insert(grid_forward.end(), {f.x(), f.y(), f.z()});
    }
  }
  grid_rotation_.upload(grid_rotation, "orientation tables");
  grid_forward_.upload(grid_forward, "orientation tables");
  pitch_cos_.upload(pitch_cos, "orientation tables");
  centre_axis_.upload(centre_axis, "orientation tables");
  cube_.upload(sphere.cube_table(), "orientation tables");
  neighbour_offset_.upload(sphere.neighbour_offsets(), "orientation tables");
  neighbours_.upload(sphere.neighbour_list(), "orientation tables");
  centre_vertex_.upload(centre_vertex, "orientation tables");
  centre_yaw_.upload(centre_yaw, "orientation tables");
  centre_pitch_.upload(centre_pitch, "orientation tables");
  kernel_offset_.upload(search.kernel_offsets(), "orientation tables");
  kernel_bins_.upload(search.kernel_bins(), "orientation tables");

  view_.grid_rotation = grid_rotation_.data();
  view_.grid_forward = grid_forward_.data();
  view_.pitch_cos = pitch_cos_.data();
  view_.centre_axis = centre_axis_.data();
  view_.sphere = {cube_.data(), neighbour_offset_.data(), neighbours_.data()};
  view_.num_bins = static_cast<std::uint32_t>(sphere.size());
  view_.centre_vertex = centre_vertex_.data();
  view_.centre_yaw_deg = centre_yaw_.data();
  view_.centre_pitch_deg = centre_pitch_.data();
  view_.kernel_offset = kernel_offset_.data();
  view_.kernel_bins = kernel_bins_.data();
  view_.num_centres = static_cast<std::uint32_t>(centre_vertex.size());
  view_.grid = grid;
  view_.frustum = settings.frustum;
  view_.half_diagonal_rad = frustum_half_diagonal_rad(settings.frustum);
  view_.num_peaks = settings.num_peaks;
  view_.refine_steps = settings.refine_steps;
}

}  // namespace reconplan::cuda
