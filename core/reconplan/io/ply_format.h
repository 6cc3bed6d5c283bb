#pragma once
// PLY meshes and point sets (ascii, binary little and big endian on reading; ascii and binary
// little endian on writing). ply_reader.cpp reads, ply_writer.cpp writes; the public point-cloud
// functions (read_point_cloud_ply, write_point_cloud_ply) are declared in mesh_io.h. Internal to io/.
#include <filesystem>
#include <string>
#include <vector>

#include "reconplan/geometry/mesh.h"
#include "reconplan/io/mesh_format_support.h"
#include "reconplan/io/mesh_io.h"

namespace reconplan::mesh_formats {

/// A PLY file's vertex element (and faces, if any), with what a point set carries besides.
struct PlyData {
  FileMesh file;
  std::vector<Vec3f> normals;
  std::vector<float> values;
  std::string value_name;
};

PlyData read_ply(const std::filesystem::path& path);
void write_ply_mesh(const std::filesystem::path& path, const TriangleMesh& mesh, PlyEncoding encoding);

}  // namespace reconplan::mesh_formats
