#pragma once
// OFF meshes (and COFF with per-vertex colours), the format of Princeton's and CGAL's tools. Internal to io/: read_mesh
// and write_mesh (mesh_io.h) choose the format.
#include <filesystem>

#include "reconplan/geometry/mesh.h"
#include "reconplan/io/mesh_format_support.h"

namespace reconplan::mesh_formats {

FileMesh read_off(const std::filesystem::path& path);
void write_off(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace reconplan::mesh_formats
