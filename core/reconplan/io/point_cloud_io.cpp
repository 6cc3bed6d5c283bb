#include "reconplan/io/point_cloud_io.h"

#include "reconplan/util/file_format.h"
#include "reconplan/io/las_io.h"
#include "reconplan/util/error.h"

namespace reconplan {

PointCloud read_point_cloud(const std::filesystem::path& path) {
  switch (const FileFormat format = detect_file_format(path)) {
    case FileFormat::Las:
    case FileFormat::Laz:
      return read_las(path);
    case FileFormat::Ply:
      return read_point_cloud_ply(path);
    default:
      throw InputError(path.string() + ": is not a point cloud reconplan reads (found " + file_format_name(format) +
                       " content; point clouds are PLY or LAS files)");
  }
}

}  // namespace reconplan
