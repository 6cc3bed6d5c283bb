// The orientation search's tables, built as OrientationSearch's constructor builds them
// (engine/orientation_search.cpp): centres are the icosphere vertices whose elevation lies within
// a bin radius of the pitch range, with the kernel orientation's pitch clamped into the range,
// and each centre's kernel is the set of bins whose centres fall inside its frustum.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "orientation_tables.h"
#include "reconplan/camera/view_pose.h"

namespace reconplan::cuda {

DeviceOrientationTables::DeviceOrientationTables(const OrientationSearch& search) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const Icosphere& sphere = search.icosphere();
  const OrientationSearchSettings& settings = search.settings();
  const std::uint32_t nv = static_cast<std::uint32_t>(sphere.size());

  std::vector<float> vertices(4 * nv, 0.0f);
  std::vector<std::uint32_t> nb_offset{0}, nb;
  for (std::uint32_t v = 0; v < nv; ++v) {
    for (int a = 0; a < 3; ++a) vertices[4 * v + a] = sphere.vertices()[v][a];
    for (std::uint32_t n : sphere.neighbours(v)) nb.push_back(n);
    nb_offset.push_back(static_cast<std::uint32_t>(nb.size()));
  }
  // Start table of the nearest-vertex walk: the nearest vertex of each cell centre of an
  // (azimuth, z) table; the walk over neighbours then finds the exact nearest vertex.
  const int table_az = 8 << sphere.subdivisions(), table_z = 4 << sphere.subdivisions();
  std::vector<std::uint32_t> table(static_cast<std::size_t>(table_az) * table_z);
  for (int iz = 0; iz < table_z; ++iz) {
    const double zc = -1.0 + 2.0 * (iz + 0.5) / table_z;
    const double rc = std::sqrt(std::max(0.0, 1.0 - zc * zc));
    for (int ia = 0; ia < table_az; ++ia) {
      const double a = -std::numbers::pi + 2.0 * std::numbers::pi * (ia + 0.5) / table_az;
      table[static_cast<std::size_t>(iz) * table_az + ia] = sphere.nearest(
          static_cast<float>(rc * std::cos(a)), static_cast<float>(rc * std::sin(a)), static_cast<float>(zc));
    }
  }

  std::vector<std::uint32_t> centre_vertex, kernel_offset{0}, kernel_bins;
  std::vector<double> centre_yaw, centre_pitch, centre_axis;
  const double tolerance_deg = sphere.max_bin_radius_rad() / kDeg;
  for (std::uint32_t v = 0; v < nv; ++v) {
    const Vec3d d = sphere.vertices()[v].cast<double>();
    const double pitch = std::asin(std::clamp(d.z(), -1.0, 1.0)) / kDeg;
    if (pitch < settings.min_pitch_deg - tolerance_deg || pitch > settings.max_pitch_deg + tolerance_deg) continue;
    const ViewPose pose = look_along(Vec3d::Zero(), d, 0.0);
    ViewPose kernel_pose;
    kernel_pose.yaw_deg = wrap_yaw_deg(pose.yaw_deg);
    kernel_pose.pitch_deg = std::clamp(pose.pitch_deg, settings.min_pitch_deg, settings.max_pitch_deg);
    const CameraRotation rot = camera_rotation(kernel_pose);
    for (std::uint32_t b = 0; b < nv; ++b) {
      const Vec3f& u = sphere.vertices()[b];
      float cx, cy, cz;
      rot.apply(u.x(), u.y(), u.z(), &cx, &cy, &cz);
      if (in_frustum(cx, cy, cz, settings.frustum)) kernel_bins.push_back(b);
    }
    centre_vertex.push_back(v);
    centre_yaw.push_back(kernel_pose.yaw_deg);
    centre_pitch.push_back(kernel_pose.pitch_deg);
    const Vec3d axis = kernel_pose.forward();
    for (int a = 0; a < 3; ++a) centre_axis.push_back(axis[a]);
    kernel_offset.push_back(static_cast<std::uint32_t>(kernel_bins.size()));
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
  vertices_.upload(vertices, "orientation tables");
  neighbour_offset_.upload(nb_offset, "orientation tables");
  neighbours_.upload(nb, "orientation tables");
  start_table_.upload(table, "orientation tables");
  centre_vertex_.upload(centre_vertex, "orientation tables");
  centre_yaw_.upload(centre_yaw, "orientation tables");
  centre_pitch_.upload(centre_pitch, "orientation tables");
  kernel_offset_.upload(kernel_offset, "orientation tables");
  kernel_bins_.upload(kernel_bins, "orientation tables");

  view_.grid_rotation = grid_rotation_.data();
  view_.grid_forward = grid_forward_.data();
  view_.pitch_cos = pitch_cos_.data();
  view_.centre_axis = centre_axis_.data();
  view_.vertices = vertices_.data();
  view_.neighbour_offset = neighbour_offset_.data();
  view_.neighbours = neighbours_.data();
  view_.start_table = start_table_.data();
  view_.table_az = table_az;
  view_.table_z = table_z;
  view_.num_bins = nv;
  view_.centre_vertex = centre_vertex_.data();
  view_.centre_yaw_deg = centre_yaw_.data();
  view_.centre_pitch_deg = centre_pitch_.data();
  view_.kernel_offset = kernel_offset_.data();
  view_.kernel_bins = kernel_bins_.data();
  view_.num_centres = static_cast<std::uint32_t>(centre_vertex.size());
  view_.num_yaw = grid.num_yaw;
  view_.num_pitch = grid.num_pitch;
  view_.yaw_step_deg = grid.yaw_step_deg;
  view_.pitch_step_deg = grid.pitch_step_deg;
  view_.min_pitch_deg = grid.min_pitch_deg;
  view_.frustum = settings.frustum;
  view_.half_diagonal_rad = frustum_half_diagonal_rad(settings.frustum);
  view_.num_peaks = settings.num_peaks;
  view_.refine_steps = settings.refine_steps;
}

}  // namespace reconplan::cuda
