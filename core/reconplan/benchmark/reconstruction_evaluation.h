#pragma once
// The whole evaluation of one reconstruction (paper §5.3): Helmert alignment from corresponding
// camera positions (or none: the reconstruction is already in the scene frame, as with COLMAP's
// point_triangulator on the known poses), ICP with scale against the ground truth, then accuracy
// and completeness of the aligned points.
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/benchmark/reconstruction_metrics.h"
#include "reconplan/benchmark/similarity_alignment.h"

namespace reconplan {

struct EvaluationInput {
  std::vector<Vec3d> points;               ///< the reconstruction, in its own frame
  std::vector<Vec3d> cameras_reconstructed;  ///< camera centres in the reconstruction's frame ...
  std::vector<Vec3d> cameras_true;           ///< ... and the same cameras in the scene (empty: no Helmert)
  bool refine_icp = true;
  IcpOptions icp;
  MetricsOptions metrics;
};

struct EvaluationOutcome {
  Similarity helmert;              ///< identity without cameras
  double helmert_rms_m = 0.0;      ///< over the camera correspondences
  bool icp_run = false;
  IcpResult icp;
  Similarity transform;            ///< the final reconstruction → scene transform
  std::vector<Vec3d> aligned;      ///< the points under `transform`
  ReconstructionMetrics metrics;
  nlohmann::json alignment_json() const;
};

/// Throws InputError for fewer than 4 camera correspondences (when any are given) or mismatched lists.
EvaluationOutcome align_and_evaluate(const EvaluationInput& input, const TriangleMesh& ground_truth);

}  // namespace reconplan
