// Which format a mesh file is in, and the checks every mesh gets on its way in and out. The
// formats themselves: obj_format, off_format, ply_reader and ply_writer (shared parts in
// mesh_format_support.h).
#include "reconplan/io/mesh_io.h"

#include <string>

#include "reconplan/geometry/local_frame.h"
#include "reconplan/io/obj_format.h"
#include "reconplan/io/off_format.h"
#include "reconplan/io/ply_format.h"
#include "reconplan/util/error.h"
#include "reconplan/util/file_format.h"

namespace reconplan {
using namespace mesh_formats;

namespace {

void require_faces(const std::filesystem::path& path, const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) {
    fail(path, 0, "contains no faces; a mesh is needed here (a point cloud cannot be used)");
  }
}

void check_writable_mesh(const std::filesystem::path& path, const TriangleMesh& mesh) {
  if (!mesh.vertex_colors.empty() && mesh.vertex_colors.size() != mesh.vertices.size()) {
    throw Error(path.string() + ": cannot write a mesh with " + std::to_string(mesh.vertex_colors.size()) +
                " colours for " + std::to_string(mesh.vertices.size()) + " vertices");
  }
  const auto n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (mesh.triangles[i].minCoeff() < 0 || mesh.triangles[i].maxCoeff() >= n) {
      throw Error(path.string() + ": cannot write triangle " + std::to_string(i) + " with a vertex index out of range");
    }
  }
}

FileMesh read_file_mesh(const std::filesystem::path& path) {
  // By content first (file_format.h): a mesh exported as .txt or .dat is still read.
  switch (const FileFormat format = detect_file_format(path)) {
    case FileFormat::Ply: return std::move(read_ply(path).file);
    case FileFormat::Off: return read_off(path);
    case FileFormat::Obj: return read_obj(path);
    case FileFormat::Unknown: break;
    default:
      fail(path, 0,
           std::string("is a ") + file_format_name(format) +
               " file, not a mesh (meshes are OBJ, PLY or OFF files; set the input's source to match)");
  }
  const std::string ext = lower_extension(path);
  if (ext == ".off") return read_off(path);
  if (ext == ".ply") return std::move(read_ply(path).file);
  fail(path, 0, "unknown mesh format '" + ext + "' (use a .obj, .ply or .off file)");
}

TriangleMesh finish_mesh(const std::filesystem::path& path, FileMesh file, const Vec3d& origin) {
  TriangleMesh mesh = std::move(file).to_mesh(origin);
  require_faces(path, mesh);
  validate_mesh(mesh, path.string());
  return mesh;
}

}  // namespace

TriangleMesh read_mesh(const std::filesystem::path& path) {
  return finish_mesh(path, read_file_mesh(path), Vec3d::Zero());
}

TriangleMesh read_mesh(const std::filesystem::path& path, Vec3d& origin) {
  FileMesh file = read_file_mesh(path);
  origin = automatic_origin_for(file.positions);
  return finish_mesh(path, std::move(file), origin);
}

void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh, PlyEncoding encoding) {
  check_writable_mesh(path, mesh);
  const std::string ext = lower_extension(path);
  if (ext == ".obj") {
    write_obj(path, mesh);
  } else if (ext == ".off") {
    write_off(path, mesh);
  } else if (ext == ".ply") {
    write_ply_mesh(path, mesh, encoding);
  } else {
    throw Error(path.string() + ": unknown mesh format '" + ext + "' (use .obj, .ply or .off)");
  }
}

}  // namespace reconplan
