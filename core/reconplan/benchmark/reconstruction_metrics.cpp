#include "reconplan/benchmark/reconstruction_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <unordered_map>

#include <tbb/parallel_for.h>

#include "reconplan/geometry/samples.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void check_options(const MetricsOptions& o) {
  for (double q : o.accuracy_quantiles) {
    if (!(q > 0.0 && q <= 1.0)) throw ConfigError("accuracy quantile " + std::to_string(q) + " must lie in (0, 1]");
  }
  for (double t : o.completeness_thresholds_m) {
    if (!(t > 0.0) || !std::isfinite(t)) {
      throw ConfigError("completeness threshold " + std::to_string(t) + " m must be positive");
    }
  }
}

std::uint64_t cell_key(const Vec3d& p, double cell) {
  const auto c = [&](double v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / cell)) & 0x1FFFFF); };
  return (c(p.x()) << 42) | (c(p.y()) << 21) | c(p.z());
}

}  // namespace

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  // Nearest rank: the smallest value with at least q · n values at or below it.
  const double rank_1 = std::ceil(q * static_cast<double>(values.size()));
  const std::size_t rank = std::min(values.size() - 1, static_cast<std::size_t>(std::max(1.0, rank_1)) - 1);
  std::nth_element(values.begin(), values.begin() + static_cast<long>(rank), values.end());
  return values[rank];
}

std::vector<char> has_point_within(std::span<const Vec3d> points, std::span<const Vec3d> queries, double radius) {
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  grid.reserve(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i) grid[cell_key(points[i], radius)].push_back(i);
  const double r2 = radius * radius;
  std::vector<char> found(queries.size(), 0);
  tbb::parallel_for(std::size_t{0}, queries.size(), [&](std::size_t k) {
    const Vec3d& q = queries[k];
    for (int dx = -1; dx <= 1 && !found[k]; ++dx) {
      for (int dy = -1; dy <= 1 && !found[k]; ++dy) {
        for (int dz = -1; dz <= 1 && !found[k]; ++dz) {
          const auto it = grid.find(cell_key(q + radius * Vec3d(dx, dy, dz), radius));
          if (it == grid.end()) continue;
          for (std::uint32_t i : it->second) {
            if ((points[i] - q).squaredNorm() <= r2) {
              found[k] = 1;
              break;
            }
          }
        }
      }
    }
  });
  return found;
}

ReconstructionMetrics evaluate_reconstruction(std::span<const Vec3d> points, const TriangleMesh& ground_truth,
                                              const TriangleBvh& ground_truth_bvh, const MetricsOptions& options) {
  check_options(options);
  if (points.empty()) throw InputError("evaluate-reconstruction: the reconstruction has no points");
  const double area = surface_area(ground_truth);
  if (!(area > 0.0)) throw InputError("evaluate-reconstruction: the ground truth has no surface area");

  ReconstructionMetrics m;
  m.points = points.size();
  m.point_distances_m.resize(points.size());
  tbb::parallel_for(std::size_t{0}, points.size(), [&](std::size_t i) {
    m.point_distances_m[i] = static_cast<float>(ground_truth_bvh.closest_point(points[i]).distance);
  });
  std::vector<double> distances(m.point_distances_m.begin(), m.point_distances_m.end());
  double sum = 0.0;
  for (double d : distances) sum += d;
  m.mean_distance_m = sum / static_cast<double>(distances.size());
  for (double q : options.accuracy_quantiles) m.accuracy_m.push_back(quantile(distances, q));

  // As many uniform ground-truth samples as the reconstruction has points (paper §6).
  const SampleSet samples = sample_surface(ground_truth, static_cast<double>(points.size()) / area, options.seed);
  std::vector<Vec3d> queries(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) queries[i] = samples.positions[i].cast<double>();
  m.ground_truth_samples = queries.size();
  for (double t : options.completeness_thresholds_m) {
    const std::vector<char> found = has_point_within(points, queries, t);
    const auto covered = static_cast<double>(std::count(found.begin(), found.end(), 1));
    m.completeness.push_back(queries.empty() ? 0.0 : covered / static_cast<double>(queries.size()));
  }
  return m;
}

std::string metrics_table_csv(std::span<const MetricsRow> rows, const MetricsOptions& options) {
  std::ostringstream out;
  out << "method,views";
  for (double q : options.accuracy_quantiles) out << ",error_" << fixed(100 * q, 0) << "_m";
  for (double t : options.completeness_thresholds_m) out << ",completeness_" << fixed(t, 3) << "m_pct";
  out << ",points,mean_error_m\n";
  for (const MetricsRow& r : rows) {
    out << r.method << ',' << r.views;
    for (double a : r.metrics.accuracy_m) out << ',' << fixed(a, 4);
    for (double c : r.metrics.completeness) out << ',' << fixed(100 * c, 2);
    out << ',' << r.metrics.points << ',' << fixed(r.metrics.mean_distance_m, 4) << '\n';
  }
  return out.str();
}

std::string metrics_table_markdown(const std::string& title, std::span<const MetricsRow> rows,
                                   const MetricsOptions& options) {
  std::ostringstream out;
  out << "| " << title;
  for (double q : options.accuracy_quantiles) out << " | Error [m] " << fixed(100 * q, 0) << " %";
  for (double t : options.completeness_thresholds_m) out << " | Comp [%] " << fixed(t, 3) << " m";
  out << " |\n|---";
  for (std::size_t i = 0; i < options.accuracy_quantiles.size() + options.completeness_thresholds_m.size(); ++i) {
    out << "|---:";
  }
  out << "|\n";
  for (const MetricsRow& r : rows) {
    out << "| " << r.method << " (" << r.views << ")";
    for (double a : r.metrics.accuracy_m) out << " | " << fixed(a, 3);
    for (double c : r.metrics.completeness) out << " | " << fixed(100 * c, 2);
    out << " |\n";
  }
  return out.str();
}

void write_error_colored_ply(const std::filesystem::path& path, std::span<const Vec3d> points,
                             std::span<const float> distances_m, double max_error_m) {
  if (points.size() != distances_m.size()) throw Error("write_error_colored_ply: points and distances differ in length");
  PointCloud cloud;
  cloud.value_name = "error_m";
  for (std::size_t i = 0; i < points.size(); ++i) {
    cloud.positions.push_back(points[i].cast<float>());
    const double t = std::clamp(distances_m[i] / std::max(max_error_m, 1e-9), 0.0, 1.0);
    // Blue (accurate) → green → red (error ≥ max_error_m).
    const double r = std::clamp(2.0 * t - 1.0, 0.0, 1.0);
    const double g = 1.0 - std::abs(2.0 * t - 1.0);
    const double b = std::clamp(1.0 - 2.0 * t, 0.0, 1.0);
    cloud.colors.emplace_back(static_cast<std::uint8_t>(std::lround(255 * r)), static_cast<std::uint8_t>(std::lround(255 * g)),
                              static_cast<std::uint8_t>(std::lround(255 * b)));
    cloud.values.push_back(distances_m[i]);
  }
  write_point_cloud_ply(path, cloud);
}

}  // namespace reconplan
