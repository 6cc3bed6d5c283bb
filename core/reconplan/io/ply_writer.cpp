#include "reconplan/io/ply_format.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "reconplan/util/error.h"

namespace reconplan {
namespace mesh_formats {
namespace {

/// Writes PLY headers and bodies; binary data is little endian whatever the host.
/// Writes a PLY file as it is made, a few MiB at a time: a city-size sample cloud (60 M points,
/// 2 GB) is never held in memory as a whole.
class PlyWriter {
 public:
  PlyWriter(const std::filesystem::path& path, PlyEncoding encoding)
      : path_(path), ascii_(encoding == PlyEncoding::Ascii), file_(path, std::ios::binary | std::ios::trunc) {
    if (!file_) {
      throw Error(path.string() + ": cannot open file for writing (" + std::strerror(errno) +
                  "); check that the directory exists and is writable");
    }
    out_ = "ply\nformat ";
    out_ += ascii_ ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
    out_ += "comment written by reconplan (ENU metres)\n";
  }
  void header_line(const std::string& line) { out_ += line + "\n"; }
  void end_header() { out_ += "end_header\n"; }
  template <class T>
  void value(T v) {
    if (ascii_) {
      if (!at_line_start_) out_ += ' ';
      if constexpr (sizeof(T) == 1) {
        append_number(out_, static_cast<int>(v));
      } else {
        append_number(out_, v);
      }
      at_line_start_ = false;
      return;
    }
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
    out_.append(reinterpret_cast<const char*>(bytes), sizeof(T));
  }
  void end_row() {
    if (ascii_) out_ += '\n';
    at_line_start_ = true;
    if (out_.size() >= kFlushBytes) flush();
  }
  /// Writes what is left and closes the file; every write is checked (a full disk is an error).
  void close() {
    flush();
    file_.close();
    if (!file_) throw Error(path_.string() + ": write failed (disk full?)");
  }

 private:
  static constexpr std::size_t kFlushBytes = std::size_t{4} << 20;
  void flush() {
    file_.write(out_.data(), static_cast<std::streamsize>(out_.size()));
    if (!file_) throw Error(path_.string() + ": write failed (disk full?)");
    out_.clear();
  }
  std::filesystem::path path_;
  bool ascii_;
  bool at_line_start_ = true;
  std::ofstream file_;
  std::string out_;
};

}  // namespace

void write_ply_mesh(const std::filesystem::path& path, const TriangleMesh& mesh, PlyEncoding encoding) {
  const bool colored = !mesh.vertex_colors.empty();
  PlyWriter w(path, encoding);
  w.header_line("element vertex " + std::to_string(mesh.num_vertices()));
  w.header_line("property float x");
  w.header_line("property float y");
  w.header_line("property float z");
  if (colored) {
    w.header_line("property uchar red");
    w.header_line("property uchar green");
    w.header_line("property uchar blue");
  }
  w.header_line("element face " + std::to_string(mesh.num_triangles()));
  w.header_line("property list uchar int vertex_indices");
  w.end_header();
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) w.value(mesh.vertices[i][k]);
    if (colored) {
      for (int k = 0; k < 3; ++k) w.value(mesh.vertex_colors[i][k]);
    }
    w.end_row();
  }
  for (const Vec3i& t : mesh.triangles) {
    w.value(std::uint8_t{3});
    for (int k = 0; k < 3; ++k) w.value(static_cast<std::int32_t>(t[k]));
    w.end_row();
  }
  w.close();
}

}  // namespace mesh_formats

void write_point_cloud_ply(const std::filesystem::path& path, const PointCloud& cloud, PlyEncoding encoding) {
  PointCloudView view;
  view.origin = cloud.origin;
  view.positions = cloud.positions;
  view.normals = cloud.normals;
  view.colors = cloud.colors;
  view.values = cloud.values;
  view.value_name = cloud.value_name;
  write_point_cloud_ply(path, view, encoding);
}

void write_point_cloud_ply(const std::filesystem::path& path, const PointCloudView& cloud, PlyEncoding encoding) {
  const std::size_t n = cloud.positions.size();
  const auto check_size = [&](std::size_t size, const char* field) {
    if (size != 0 && size != n) {
      throw Error(path.string() + ": point cloud has " + std::to_string(size) + " " + field + " for " +
                  std::to_string(n) + " points (need none or one per point)");
    }
  };
  check_size(cloud.normals.size(), "normals");
  check_size(cloud.colors.size(), "colours");
  check_size(cloud.values.size(), "values");
  const bool valid_name = !cloud.value_name.empty() &&
                          std::none_of(cloud.value_name.begin(), cloud.value_name.end(), mesh_formats::is_space);
  if (!cloud.values.empty() && !valid_name) {
    throw Error(path.string() + ": point value name '" + cloud.value_name +
                "' is not a valid PLY property name (non-empty, no spaces)");
  }
  // A shifted cloud is written in its file coordinates, which need double precision.
  const bool shifted = cloud.origin != Vec3d::Zero();
  mesh_formats::PlyWriter w(path, encoding);
  w.header_line("element vertex " + std::to_string(n));
  for (const char* axis : {"x", "y", "z"})
    w.header_line(std::string(shifted ? "property double " : "property float ") + axis);
  if (!cloud.normals.empty()) {
    for (const char* axis : {"nx", "ny", "nz"}) w.header_line(std::string("property float ") + axis);
  }
  if (!cloud.colors.empty()) {
    for (const char* c : {"red", "green", "blue"}) w.header_line(std::string("property uchar ") + c);
  }
  if (!cloud.values.empty()) w.header_line("property float " + cloud.value_name);
  w.end_header();
  for (std::size_t i = 0; i < n; ++i) {
    if (shifted) {
      const Vec3d p = cloud.positions[i].cast<double>() + cloud.origin;
      for (int k = 0; k < 3; ++k) w.value(p[k]);
    } else {
      for (int k = 0; k < 3; ++k) w.value(cloud.positions[i][k]);
    }
    if (!cloud.normals.empty()) {
      for (int k = 0; k < 3; ++k) w.value(cloud.normals[i][k]);
    }
    if (!cloud.colors.empty()) {
      for (int k = 0; k < 3; ++k) w.value(cloud.colors[i][k]);
    }
    if (!cloud.values.empty()) w.value(cloud.values[i]);
    w.end_row();
  }
  w.close();
}

}  // namespace reconplan
