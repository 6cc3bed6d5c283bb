#include "reconplan/benchmark/similarity_alignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/SVD>
#include <tbb/parallel_for.h>

#include "reconplan/util/error.h"

namespace reconplan {

Similarity Similarity::compose(const Similarity& other) const {
  Similarity s;
  s.scale = scale * other.scale;
  s.rotation = rotation * other.rotation;
  s.translation = scale * (rotation * other.translation) + translation;
  return s;
}

Similarity umeyama_similarity(std::span<const Vec3d> source, std::span<const Vec3d> target) {
  if (source.size() != target.size()) {
    throw InputError("alignment: " + std::to_string(source.size()) + " source but " + std::to_string(target.size()) +
                     " target positions; they must correspond one to one");
  }
  const std::size_t n = source.size();
  if (n < 3) {
    throw InputError("alignment: " + std::to_string(n) + " corresponding positions; a similarity needs at least 3 "
                     "(4 or more recommended)");
  }
  Vec3d mean_s = Vec3d::Zero(), mean_t = Vec3d::Zero();
  for (std::size_t i = 0; i < n; ++i) mean_s += source[i], mean_t += target[i];
  mean_s /= static_cast<double>(n);
  mean_t /= static_cast<double>(n);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double variance_s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3d ds = source[i] - mean_s, dt = target[i] - mean_t;
    covariance += dt * ds.transpose();
    variance_s += ds.squaredNorm();
  }
  covariance /= static_cast<double>(n);
  variance_s /= static_cast<double>(n);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3d sigma = svd.singularValues();
  if (!(variance_s > 0.0) || sigma(1) <= 1e-12 * std::max(1.0, sigma(0))) {
    throw InputError("alignment: the corresponding positions are (nearly) collinear or coincident; a similarity is "
                     "not determined (use positions spread in at least two directions)");
  }
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) d(2, 2) = -1.0;  // no reflection
  Similarity s;
  s.rotation = svd.matrixU() * d * svd.matrixV().transpose();
  s.scale = (sigma(0) * d(0, 0) + sigma(1) * d(1, 1) + sigma(2) * d(2, 2)) / variance_s;
  s.translation = mean_t - s.scale * (s.rotation * mean_s);
  return s;
}

double alignment_rms(const Similarity& transform, std::span<const Vec3d> source, std::span<const Vec3d> target) {
  if (source.empty() || source.size() != target.size()) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < source.size(); ++i) sum += (target[i] - transform.apply(source[i])).squaredNorm();
  return std::sqrt(sum / static_cast<double>(source.size()));
}

IcpResult icp_with_scale(std::span<const Vec3d> points, const TriangleBvh& surface, const Similarity& start,
                         const IcpOptions& options) {
  if (options.max_iterations < 1 || !(options.max_pair_distance_m > 0.0) || options.max_points < 3) {
    throw ConfigError("ICP: max_iterations >= 1, max_pair_distance_m > 0 and max_points >= 3 are needed");
  }
  // An even subsample keeps iterations cheap on dense reconstructions.
  std::vector<Vec3d> used;
  const std::size_t stride = std::max<std::size_t>(1, (points.size() + options.max_points - 1) / options.max_points);
  for (std::size_t i = 0; i < points.size(); i += stride) used.push_back(points[i]);

  IcpResult result;
  result.transform = start;
  std::vector<Vec3d> closest(used.size());
  std::vector<char> valid(used.size());
  double previous_rms = std::numeric_limits<double>::infinity();
  for (int it = 0; it < options.max_iterations; ++it) {
    tbb::parallel_for(std::size_t{0}, used.size(), [&](std::size_t i) {
      const auto c = surface.closest_point(result.transform.apply(used[i]), options.max_pair_distance_m);
      valid[i] = std::isfinite(c.distance);
      closest[i] = c.point;
    });
    std::vector<Vec3d> source, target;
    for (std::size_t i = 0; i < used.size(); ++i) {
      if (valid[i]) source.push_back(used[i]), target.push_back(closest[i]);
    }
    if (source.size() < 3) {
      throw InputError("ICP: only " + std::to_string(source.size()) + " reconstructed points lie within " +
                       std::to_string(options.max_pair_distance_m) + " m of the ground truth after the initial "
                       "alignment; check the camera correspondences or raise the ICP pair distance");
    }
    const double rms_before = alignment_rms(result.transform, source, target);
    Similarity next = umeyama_similarity(source, target);
    if (!options.estimate_scale) {
      // Rigid: keep the current scale, re-solve the translation for it.
      Vec3d ms = Vec3d::Zero(), mt = Vec3d::Zero();
      for (std::size_t i = 0; i < source.size(); ++i) ms += source[i], mt += target[i];
      ms /= static_cast<double>(source.size()), mt /= static_cast<double>(source.size());
      next.scale = result.transform.scale;
      next.translation = mt - next.scale * (next.rotation * ms);
    }
    result.transform = next;
    result.iterations = it + 1;
    result.pairs = source.size();
    result.rms = alignment_rms(result.transform, source, target);
    // An absolute criterion: with exact data the RMS falls geometrically, so its relative change
    // would never become small.
    const double improvement = previous_rms - rms_before;
    previous_rms = rms_before;
    if (std::abs(improvement) < options.tolerance_m || rms_before < 1e-12) {
      result.converged = true;
      break;
    }
  }
  // The final RMS against the surface under the final transform.
  double sum = 0.0;
  std::size_t pairs = 0;
  for (const Vec3d& p : used) {
    const auto c = surface.closest_point(result.transform.apply(p), options.max_pair_distance_m);
    if (std::isfinite(c.distance)) sum += c.distance * c.distance, ++pairs;
  }
  result.pairs = pairs;
  result.rms = pairs ? std::sqrt(sum / static_cast<double>(pairs)) : 0.0;
  return result;
}

}  // namespace reconplan
