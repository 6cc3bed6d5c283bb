#pragma once
// Aligning a reconstruction with the ground truth (paper §5.3): a Helmert transform (7-parameter
// similarity: scale, rotation, translation) from corresponding camera positions, by Umeyama's
// closed form, then refined by ICP with scale against the ground-truth surface (point to closest
// point on the mesh, TriangleBvh), reporting the final RMS.
#include <cstddef>
#include <span>
#include <vector>

#include "reconplan/geometry/triangle_bvh.h"

namespace reconplan {

struct Similarity {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3d translation = Vec3d::Zero();

  Vec3d apply(const Vec3d& p) const { return scale * (rotation * p) + translation; }
  /// this ∘ other (apply other first).
  Similarity compose(const Similarity& other) const;
};

/// The similarity minimising Σ |target_i − T(source_i)|² (Umeyama 1991). Needs ≥ 3 non-collinear
/// pairs (the paper uses ≥ 4 camera positions); throws InputError for fewer or degenerate sets.
Similarity umeyama_similarity(std::span<const Vec3d> source, std::span<const Vec3d> target);

/// RMS of |target_i − T(source_i)|.
double alignment_rms(const Similarity& transform, std::span<const Vec3d> source, std::span<const Vec3d> target);

struct IcpOptions {
  int max_iterations = 50;
  double tolerance_m = 1e-5;        ///< stop when an iteration improves the RMS by less than this
  double max_pair_distance_m = 1.0; ///< pairs farther apart (after the current transform) are ignored
  std::size_t max_points = 50000;   ///< points used per iteration (an even subsample)
  bool estimate_scale = true;
};

struct IcpResult {
  Similarity transform;       ///< maps the points onto the surface (includes the start transform)
  double rms = 0.0;           ///< RMS point-to-surface distance of the pairs used at the end
  std::size_t pairs = 0;      ///< pairs within max_pair_distance_m at the end
  int iterations = 0;
  bool converged = false;
};

/// Refines `start` so that the transformed points lie on the surface. Throws InputError if fewer
/// than 3 points lie within max_pair_distance_m of the surface under `start`.
IcpResult icp_with_scale(std::span<const Vec3d> points, const TriangleBvh& surface, const Similarity& start,
                         const IcpOptions& options = {});

}  // namespace reconplan
