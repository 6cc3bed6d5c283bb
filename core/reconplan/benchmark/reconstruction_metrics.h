#pragma once
// Accuracy and completeness of a reconstruction against the ground truth (paper §5.3, Tables 3
// and 4):
//   accuracy: the distance from each reconstructed point to the ground-truth surface, reported at
//             the 90 % and 95 % quantiles ("90 % of the points are closer than x m");
//   completeness: uniform samples on the ground truth, as many as the reconstruction has points,
//             and the fraction of them with a reconstructed point within each threshold
//             (0.075, 0.05 and 0.02 m by default).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "reconplan/geometry/mesh.h"
#include "reconplan/io/mesh_io.h"
#include "reconplan/geometry/triangle_bvh.h"

namespace reconplan {

struct MetricsOptions {
  std::vector<double> accuracy_quantiles = {0.90, 0.95};
  std::vector<double> completeness_thresholds_m = {0.075, 0.05, 0.02};
  std::uint64_t seed = 1;                 ///< of the ground-truth samples
};

struct ReconstructionMetrics {
  std::size_t points = 0;                 ///< reconstructed points evaluated
  std::size_t ground_truth_samples = 0;
  std::vector<double> accuracy_m;         ///< per quantile of MetricsOptions
  std::vector<double> completeness;       ///< fractions in [0, 1], per threshold
  double mean_distance_m = 0.0;
  std::vector<float> point_distances_m;   ///< per reconstructed point, to the ground truth
};

/// The metrics of `points` (already aligned) against `ground_truth` (its BVH given for reuse).
/// Throws InputError for an empty reconstruction or ground truth, ConfigError for bad options.
ReconstructionMetrics evaluate_reconstruction(std::span<const Vec3d> points, const TriangleMesh& ground_truth,
                                              const TriangleBvh& ground_truth_bvh, const MetricsOptions& options);

/// The q-quantile (0..1) of values (nearest rank on the sorted values); 0 for an empty set.
double quantile(std::vector<double> values, double q);

/// For each query, whether a point lies within `radius` (a uniform hash grid of cell `radius`).
std::vector<char> has_point_within(std::span<const Vec3d> points, std::span<const Vec3d> queries, double radius);

/// One row of the paper's Tables 3 and 4.
struct MetricsRow {
  std::string method;     ///< e.g. "simplex"
  std::size_t views = 0;  ///< shown as "method (views)"
  ReconstructionMetrics metrics;
};
/// The table as CSV (method, views, error_90_m, error_95_m, comp_0.075m_pct, ...).
std::string metrics_table_csv(std::span<const MetricsRow> rows, const MetricsOptions& options);
/// The table as Markdown in the layout of Tables 3 and 4: Error [m] at the quantiles, Comp [%] at the thresholds.
std::string metrics_table_markdown(const std::string& title, std::span<const MetricsRow> rows,
                                   const MetricsOptions& options);

/// The points coloured by their distance to the ground truth (blue 0 → red at `max_error_m`),
/// with the distance as the float property `error_m`.
void write_error_colored_ply(const std::filesystem::path& path, std::span<const Vec3d> points,
                             std::span<const float> distances_m, double max_error_m);

}  // namespace reconplan
