#pragma once
// Reading and writing meshes and point sets: OBJ, PLY (ASCII and binary little endian) and OFF.
#include <filesystem>
#include <span>
#include <vector>

#include "reconplan/geometry/mesh.h"

namespace reconplan {

/// Reads OBJ, PLY (ascii / binary_little_endian / binary_big_endian) or OFF, chosen by extension.
/// Throws InputError with the path (and line where it applies) on unreadable or invalid files.
TriangleMesh read_mesh(const std::filesystem::path& path);

enum class PlyEncoding { Ascii, BinaryLittleEndian };
/// Writes by extension (.obj, .ply, .off). PLY gets vertex colours if the mesh has them.
void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh,
                PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);

/// A point set with optional normals, colours and one float property per point.
struct PointCloud {
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;                                  ///< empty or one per point
  std::vector<Eigen::Matrix<std::uint8_t, 3, 1>> colors;      ///< empty or one per point
  std::vector<float> values;                                   ///< empty or one per point
  std::string value_name = "value";                            ///< PLY property name of values
};
PointCloud read_point_cloud_ply(const std::filesystem::path& path);
void write_point_cloud_ply(const std::filesystem::path& path, const PointCloud& cloud,
                           PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);

}  // namespace reconplan
