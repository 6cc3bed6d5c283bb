#pragma once
// Reading and writing meshes and point sets: OBJ, PLY (ASCII and binary little endian) and OFF.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "reconplan/geometry/mesh.h"

namespace reconplan {

/// Reads OBJ, PLY (ascii / binary_little_endian / binary_big_endian) or OFF, chosen by extension.
/// Throws InputError with the path (and line where it applies) on unreadable or invalid files.
TriangleMesh read_mesh(const std::filesystem::path& path);
/// The same, for inputs that may lie in a projected CRS: coordinates are parsed in double and
/// shifted by `origin` (automatic_origin_for in local_frame.h: zero for local data) before they
/// are rounded to float, so vertices = file coordinates − origin to float precision near zero.
TriangleMesh read_mesh(const std::filesystem::path& path, Vec3d& origin);

enum class PlyEncoding { Ascii, BinaryLittleEndian };
/// Writes by extension (.obj, .ply, .off). PLY gets vertex colours if the mesh has them.
void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh,
                PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);

/// A point set with optional normals, colours and one float property per point.
struct PointCloud {
  /// File coordinates of the local frame: positions = file coordinates − origin. Readers choose
  /// it (automatic_origin_for in local_frame.h), so that clouds in a projected CRS keep
  /// millimetres; writers put it back (in double) when it is not zero.
  Vec3d origin = Vec3d::Zero();
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;                                  ///< empty or one per point
  std::vector<Eigen::Matrix<std::uint8_t, 3, 1>> colors;      ///< empty or one per point
  std::vector<float> values;                                   ///< empty or one per point
  std::string value_name = "value";                            ///< PLY property name of values
  std::vector<std::uint8_t> classes;  ///< empty or one ASPRS class per point (LAS: 2 = ground)
  std::size_t withheld = 0;  ///< LAS: points flagged withheld (deleted by the specification), not read
  std::string crs;  ///< the CRS the file names (LAS: WKT, or "EPSG:n[+m]" from GeoTIFF keys); else empty
};
PointCloud read_point_cloud_ply(const std::filesystem::path& path);

/// The arrays of a point cloud to write, borrowed (a city's 60 M samples are written without a
/// copy); empty spans are properties the file does not have.
struct PointCloudView {
  Vec3d origin = Vec3d::Zero();
  std::span<const Vec3f> positions;
  std::span<const Vec3f> normals;
  std::span<const Eigen::Matrix<std::uint8_t, 3, 1>> colors;
  std::span<const float> values;
  std::string value_name = "value";
};
void write_point_cloud_ply(const std::filesystem::path& path, const PointCloudView& cloud,
                           PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);
void write_point_cloud_ply(const std::filesystem::path& path, const PointCloud& cloud,
                           PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);

}  // namespace reconplan
