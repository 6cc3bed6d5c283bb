// `reconplan evaluate-reconstruction`: accuracy and completeness of a reconstruction (paper §5.3,
// Tables 3 and 4). The ground truth is --ground-truth (a mesh file) or the config's scene (a
// preset's mesh without the invisible slab base, or scene.mesh). Alignment: a Helmert transform
// from the camera centres of --reconstructed-cameras (COLMAP images.txt or a views file) to those
// of --true-cameras (the views file that was rendered), refined by ICP with scale; without
// cameras the reconstruction is taken to be in the scene frame already (COLMAP point_triangulator
// on the known poses) and only ICP runs.
//   reconplan evaluate-reconstruction --set scene.preset=ny1-like --reconstruction fused.ply
//       --method simplex --views 120 -o out/eval   (one line)
// writes metrics.csv and metrics.md (one row in the layout of Tables 3/4), errors.ply (points
// coloured by error) and evaluation.json (alignment, metrics).
#include <cctype>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>

#include <spdlog/spdlog.h>

#include "reconplan/benchmark/colmap_model.h"
#include "reconplan/benchmark/reconstruction_evaluation.h"
#include "reconplan/cli/command.h"
#include "reconplan/cli/common.h"
#include "reconplan/io/mesh_io.h"
#include "reconplan/io/view_io.h"
#include "reconplan/planning/engine_session.h"
#include "reconplan/util/error.h"

namespace reconplan::cli {
namespace {

struct EvaluateReconstructionOptions {
  ConfigOptions config;
  std::string reconstruction, ground_truth, reconstructed_cameras, true_cameras;
  std::string output_dir = "out/evaluation";
  std::string method = "reconstruction";
  std::size_t views = 0;
  bool no_icp = false;
  double icp_distance_m = 1.0;
  std::vector<double> thresholds = {0.075, 0.05, 0.02};
  double color_max_m = 0.1;
};

std::vector<Vec3d> read_points(const std::filesystem::path& path) {
  std::vector<Vec3f> positions;
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // A PLY may be a point cloud or a mesh: its vertices are the points either way.
  positions = ext == ".ply" ? read_point_cloud_ply(path).positions : read_mesh(path).vertices;
  std::vector<Vec3d> points;
  points.reserve(positions.size());
  for (const Vec3f& p : positions) {
    if (p.allFinite()) points.push_back(p.cast<double>());
  }
  if (points.empty()) throw InputError("evaluate-reconstruction: '" + path.string() + "' has no finite points");
  return points;
}

/// Corresponding camera centres: the reconstructed ones by rendered image name (COLMAP) or index.
void read_correspondences(const EvaluateReconstructionOptions& o, EvaluationInput& input) {
  if (o.reconstructed_cameras.empty() != o.true_cameras.empty()) {
    throw InputError("evaluate-reconstruction: give both --reconstructed-cameras and --true-cameras, or neither");
  }
  if (o.true_cameras.empty()) return;
  const std::vector<ViewPose> truth = read_views(o.true_cameras);
  const std::filesystem::path rec = o.reconstructed_cameras;
  if (rec.extension() == ".txt") {
    for (const ColmapImageCenter& image : read_colmap_image_centers(rec)) {
      const long index = rendered_image_index(image.name);
      if (index < 0 || static_cast<std::size_t>(index) >= truth.size()) {
        spdlog::warn("evaluate-reconstruction: image '{}' matches no view of {}; skipped", image.name, o.true_cameras);
        continue;
      }
      input.cameras_reconstructed.push_back(image.center);
      input.cameras_true.push_back(truth[static_cast<std::size_t>(index)].position);
    }
  } else {
    const std::vector<ViewPose> reconstructed = read_views(rec);
    if (reconstructed.size() != truth.size()) {
      throw InputError("evaluate-reconstruction: " + rec.string() + " has " + std::to_string(reconstructed.size()) +
                       " views but " + o.true_cameras + " has " + std::to_string(truth.size()) +
                       " (views files correspond by index)");
    }
    for (std::size_t i = 0; i < truth.size(); ++i) {
      input.cameras_reconstructed.push_back(reconstructed[i].position);
      input.cameras_true.push_back(truth[i].position);
    }
  }
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream file(path);
  file << text;
  if (!file) throw InputError("cannot write '" + path.string() + "'");
}

int run_evaluate_reconstruction(const EvaluateReconstructionOptions& o) {
  const ConfigNode root = load_config_from_options(o.config);
  const TriangleMesh ground_truth = o.ground_truth.empty() ? scene_mesh_from_config(root) : read_mesh(o.ground_truth);
  validate_mesh(ground_truth, o.ground_truth.empty() ? "the scene's ground truth" : o.ground_truth);

  EvaluationInput input;
  input.points = read_points(o.reconstruction);
  read_correspondences(o, input);
  input.refine_icp = !o.no_icp;
  input.icp.max_pair_distance_m = o.icp_distance_m;
  input.metrics.completeness_thresholds_m = o.thresholds;
  input.metrics.seed = root.find("seed") ? static_cast<std::uint64_t>(root.at("seed").as_int()) : 1;
  const EvaluationOutcome outcome = align_and_evaluate(input, ground_truth);

  const std::filesystem::path out = o.output_dir;
  std::filesystem::create_directories(out);
  const MetricsRow row{o.method, o.views, outcome.metrics};
  write_text(out / "metrics.csv", metrics_table_csv({&row, 1}, input.metrics));
  const std::string markdown = metrics_table_markdown("method (views)", {&row, 1}, input.metrics);
  write_text(out / "metrics.md", markdown);
  write_error_colored_ply(out / "errors.ply", outcome.aligned, outcome.metrics.point_distances_m, o.color_max_m);
  nlohmann::json metrics = {{"points", outcome.metrics.points},
                            {"ground_truth_samples", outcome.metrics.ground_truth_samples},
                            {"mean_error_m", outcome.metrics.mean_distance_m}};
  for (std::size_t i = 0; i < input.metrics.accuracy_quantiles.size(); ++i) {
    metrics["accuracy_m"][std::to_string(input.metrics.accuracy_quantiles[i])] = outcome.metrics.accuracy_m[i];
  }
  for (std::size_t i = 0; i < o.thresholds.size(); ++i) {
    metrics["completeness"][std::to_string(o.thresholds[i])] = outcome.metrics.completeness[i];
  }
  const nlohmann::json report = {{"reconstruction", o.reconstruction}, {"method", o.method}, {"views", o.views},
                                 {"alignment", outcome.alignment_json()}, {"metrics", metrics}};
  write_text(out / "evaluation.json", report.dump(2) + "\n");
  std::printf("%s\nalignment RMS: Helmert %.4f m, ICP %.4f m; outputs in %s\n", markdown.c_str(),
              outcome.helmert_rms_m, outcome.icp_run ? outcome.icp.rms : 0.0, out.string().c_str());
  return 0;
}

const CommandRegistration kEvaluateReconstruction{
    "evaluate-reconstruction",
    "Accuracy and completeness of a reconstruction against the ground truth (Helmert + ICP alignment)", 61,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<EvaluateReconstructionOptions>();
      add_config_options(sub, o->config);
      sub.add_option("--reconstruction", o->reconstruction, "Reconstructed points or mesh (PLY, OBJ, OFF)")->required();
      sub.add_option("--ground-truth", o->ground_truth, "Ground-truth mesh (default: the config's scene)");
      sub.add_option("--reconstructed-cameras", o->reconstructed_cameras,
                     "Camera centres in the reconstruction's frame: COLMAP images.txt or a views file");
      sub.add_option("--true-cameras", o->true_cameras, "The rendered views file (e.g. out/render/views.csv)");
      sub.add_flag("--no-icp", o->no_icp, "Skip the ICP refinement");
      sub.add_option("--icp-distance", o->icp_distance_m, "ICP ignores pairs farther apart than this, m")
          ->check(CLI::PositiveNumber);
      sub.add_option("--thresholds", o->thresholds, "Completeness thresholds, m (default 0.075 0.05 0.02)");
      sub.add_option("--color-max", o->color_max_m, "Error shown red in errors.ply, m")->check(CLI::PositiveNumber);
      sub.add_option("--method", o->method, "Row label of the table (e.g. simplex)");
      sub.add_option("--views", o->views, "View count shown in the row label");
      sub.add_option("-o,--output", o->output_dir, "Output directory (default out/evaluation)");
      return [o] { return run_evaluate_reconstruction(*o); };
    }};

}  // namespace
}  // namespace reconplan::cli
