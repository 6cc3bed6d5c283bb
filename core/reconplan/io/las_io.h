#pragma once
// ASPRS LAS point clouds, versions 1.0 to 1.4, point data record formats 0 to 10, uncompressed.
// Debian packages no LAS library, so the format is read here from its specification: the public
// header block (scale, offset, counts, bounds), the variable-length records that name the CRS
// (OGC WKT, record 2112, or GeoTIFF keys, record 34735, also as 1.4 extended records), and the
// point records (X, Y, Z as scaled int32, classification, RGB where the format has it). Points
// flagged withheld are deleted by the specification: they are counted, not read.
//
// Coordinates are exact: X·scale + offset is computed in double and shifted to the local origin
// (local_frame.h) before the one rounding to float. LAZ (compressed LAS) is refused with the
// command that converts it.
#include <filesystem>
#include <string_view>

#include "reconplan/io/mesh_io.h"

namespace reconplan {

/// Reads a LAS file. positions = exact coordinates − cloud.origin; classes: the ASPRS class of
/// each point; colors where the format has RGB; crs from the projection records. Throws
/// InputError naming the file and what is wrong (truncated, bad scale, LAZ, unknown format).
PointCloud read_las(const std::filesystem::path& path);

}  // namespace reconplan
