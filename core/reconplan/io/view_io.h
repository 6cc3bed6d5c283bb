#pragma once
// Reading and writing camera networks: lists of 5D view poses (docs/conventions.md).
//
// CSV (.csv): one header line naming the columns, then one view per line.
//   x, y, z      position, local ENU metres (x east, y north, z up)
//   yaw_deg      heading of the optical axis, degrees clockwise from north (0 north, 90 east)
//   pitch_deg    elevation of the optical axis, degrees in [-90, 90] (-90 nadir, 0 horizon)
// Columns may come in any order; further columns (e.g. "id", "gsd_m") are allowed and ignored.
// Lines starting with '#' and blank lines are skipped. Example:
//   # reconplan views
//   x,y,z,yaw_deg,pitch_deg
//   10.5,-3,25,90,-45
//
// JSON (.json): {"views": [{"x": 10.5, "y": -3, "z": 25, "yaw_deg": 90, "pitch_deg": -45}, ...]}
// (further keys per view and at the top level are ignored).
//
// Errors are InputError naming the file and the line (CSV, JSON syntax) or the view index (JSON).
#include <filesystem>
#include <istream>
#include <span>
#include <string>
#include <vector>

#include "reconplan/camera/view_pose.h"

namespace reconplan {

/// Reads .csv or .json by extension.
std::vector<ViewPose> read_views(const std::filesystem::path& path);
/// Writes .csv or .json by extension (numbers with full round-trip precision).
void write_views(const std::filesystem::path& path, std::span<const ViewPose> views);

/// Stream forms; `source` names the input in error messages (e.g. the file name).
std::vector<ViewPose> read_views_csv(std::istream& in, const std::string& source);
std::vector<ViewPose> read_views_json(std::istream& in, const std::string& source);
std::string views_to_csv(std::span<const ViewPose> views);
std::string views_to_json(std::span<const ViewPose> views);

}  // namespace reconplan
