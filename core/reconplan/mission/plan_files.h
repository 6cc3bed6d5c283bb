#pragma once
// A finished plan read back for `reconplan export`: PLAN_DIR/trajectory.json, views.json (else
// views.csv) and georeference.json (else the georeference in trajectory.json). Every value is
// read with checked accessors, so a file of an unexpected shape (edited, truncated, from another
// tool) is one InputError naming the file and the key; tests/fuzz/fuzz_plan_files.cpp fuzzes it.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "reconplan/camera/camera.h"
#include "reconplan/camera/view_pose.h"
#include "reconplan/geometry/types.h"
#include "reconplan/mission/geodetic.h"
#include "reconplan/mission/plan_missions.h"
#include "reconplan/trajectory/trajectory.h"

namespace reconplan {

struct PlanFiles {
  Trajectory trajectory;
  std::vector<ViewPose> views;
  std::filesystem::path views_path;      ///< views.json or views.csv
  std::optional<Box3d> geofence;         ///< the plan's geofence box (trajectory.json geofence_enu)
  Camera camera;                         ///< trajectory.json camera, else the default camera
  std::unique_ptr<GeodeticFrame> frame;  ///< where the plan is on Earth; null if unknown
  std::vector<std::string> warnings;     ///< for the missions' summary
};

/// Reads the plan in `plan_dir`. `mission` supplies what the plan does not store (formats, a
/// geodetic origin for plans without a georeference, a vertical datum that overrides the plan's)
/// and receives the plan's speed, hold time, gimbal and yaw rate, so missions keep its timing.
/// Throws InputError naming the file on anything missing or malformed.
PlanFiles read_plan_files(const std::filesystem::path& plan_dir, PlanMissionOptions& mission);

}  // namespace reconplan
