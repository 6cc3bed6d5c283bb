#pragma once
// Point clouds from any format reconplan reads, chosen by the file's content (file_format.h):
// PLY (ASCII or binary, float or double coordinates) and LAS 1.0–1.4. Coordinates are exact to
// float precision around the cloud's origin (PointCloud::origin, local_frame.h).
#include <filesystem>

#include "reconplan/io/mesh_io.h"

namespace reconplan {

/// Throws InputError naming the file for formats that are not point clouds, LAZ (with the
/// command that converts it) and every reader error.
PointCloud read_point_cloud(const std::filesystem::path& path);

}  // namespace reconplan
