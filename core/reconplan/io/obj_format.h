#pragma once
// Wavefront OBJ meshes: vertices (with the common 'v x y z r g b' colour extension) and polygonal faces,
// fan-triangulated. Internal to io/: read_mesh and write_mesh (mesh_io.h) choose the format.
#include <filesystem>

#include "reconplan/geometry/mesh.h"
#include "reconplan/io/mesh_format_support.h"

namespace reconplan::mesh_formats {

FileMesh read_obj(const std::filesystem::path& path);
void write_obj(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace reconplan::mesh_formats
