#pragma once
// What a plan wrote into its output directory (core/reconplan/pipeline/plan_pipeline.h), read
// back for the report: summary.json, config.yaml, views.json, trajectory.json, the samples before
// and after optimization, the scene or proxy mesh and the SVG plots. Everything but summary.json
// is optional (a plan without optimizer or tour writes less; `reconplan evaluate` writes only
// summary.json, views.csv, samples.ply and the histogram); unreadable files are InputErrors.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/camera/camera.h"
#include "reconplan/camera/view_pose.h"
#include "reconplan/geometry/mesh.h"
#include "reconplan/io/mesh_io.h"
#include "reconplan/trajectory/trajectory.h"

namespace reconplan::report {

struct SvgPlot {
  std::string file;  ///< file name in the output directory
  std::string svg;   ///< its text
};

struct PlanOutputs {
  std::filesystem::path dir;
  nlohmann::json summary;
  std::string config_yaml;             ///< config.yaml as written (the resolved config)
  Camera camera;                       ///< from config.yaml's camera section
  double max_view_distance_m = 0.0;    ///< d_max of the heuristic (summary: results.engine)
  double max_observation_angle_deg = 85.0;
  std::vector<ViewPose> views;         ///< the final views (views.json)
  std::optional<Trajectory> trajectory;
  TriangleMesh mesh;                   ///< scene.ply where the plan had a scene, else proxy.ply
  std::string mesh_file;
  std::optional<PointCloud> initial_samples;  ///< initial_samples.ply (h of the initial network)
  std::optional<PointCloud> samples;          ///< samples.ply (h of the optimized views)
  std::vector<SvgPlot> plots;
};

/// Throws InputError naming the file when `dir` holds no summary.json or a file is unreadable.
PlanOutputs read_plan_outputs(const std::filesystem::path& dir);

}  // namespace reconplan::report
