#include "reconplan/benchmark/reconstruction_evaluation.h"

#include <spdlog/spdlog.h>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

nlohmann::json similarity_json(const Similarity& s) {
  nlohmann::json r = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) r.push_back({s.rotation(i, 0), s.rotation(i, 1), s.rotation(i, 2)});
  return {{"scale", s.scale}, {"rotation", r}, {"translation", {s.translation.x(), s.translation.y(), s.translation.z()}}};
}

}  // namespace

nlohmann::json EvaluationOutcome::alignment_json() const {
  nlohmann::json j = {{"helmert", similarity_json(helmert)}, {"helmert_rms_m", helmert_rms_m},
                      {"final", similarity_json(transform)}, {"icp_run", icp_run}};
  if (icp_run) {
    j["icp"] = {{"rms_m", icp.rms}, {"pairs", icp.pairs}, {"iterations", icp.iterations}, {"converged", icp.converged}};
  }
  return j;
}

EvaluationOutcome align_and_evaluate(const EvaluationInput& input, const TriangleMesh& ground_truth) {
  if (input.points.empty()) throw InputError("evaluate-reconstruction: the reconstruction has no points");
  if (input.cameras_reconstructed.size() != input.cameras_true.size()) {
    throw InputError("evaluate-reconstruction: " + std::to_string(input.cameras_reconstructed.size()) +
                     " reconstructed but " + std::to_string(input.cameras_true.size()) + " true camera positions");
  }
  EvaluationOutcome out;
  if (!input.cameras_true.empty()) {
    if (input.cameras_true.size() < 4) {
      throw InputError("evaluate-reconstruction: " + std::to_string(input.cameras_true.size()) +
                       " corresponding cameras; the Helmert alignment needs at least 4");
    }
    out.helmert = umeyama_similarity(input.cameras_reconstructed, input.cameras_true);
    out.helmert_rms_m = alignment_rms(out.helmert, input.cameras_reconstructed, input.cameras_true);
    spdlog::info("evaluate-reconstruction: Helmert from {} cameras, scale {:.6f}, RMS {:.4f} m",
                 input.cameras_true.size(), out.helmert.scale, out.helmert_rms_m);
  }
  const TriangleBvh bvh(ground_truth);
  out.transform = out.helmert;
  if (input.refine_icp) {
    out.icp = icp_with_scale(input.points, bvh, out.helmert, input.icp);
    out.icp_run = true;
    out.transform = out.icp.transform;
    spdlog::info("evaluate-reconstruction: ICP with scale: {} iterations, {} pairs, RMS {:.4f} m", out.icp.iterations,
                 out.icp.pairs, out.icp.rms);
  }
  out.aligned.reserve(input.points.size());
  for (const Vec3d& p : input.points) out.aligned.push_back(out.transform.apply(p));
  out.metrics = evaluate_reconstruction(out.aligned, ground_truth, bvh, input.metrics);
  return out;
}

}  // namespace reconplan
