#include "reconplan/planning/evaluation_report.h"

#include <algorithm>
#include <cmath>

#include <spdlog/fmt/fmt.h>

#include "reconplan/io/mesh_io.h"
#include "reconplan/planning/svg_histogram.h"
#include "reconplan/util/error.h"

namespace reconplan {

std::array<std::uint8_t, 3> reconstructability_color(float h, float h_clamp) {
  // Samples of matplotlib's viridis at 0, 1/4, 1/2, 3/4, 1, linearly interpolated.
  static const float stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  const float t = std::isfinite(h) ? std::clamp(h / h_clamp, 0.0f, 1.0f) * 4.0f : 0.0f;
  const int i = std::min(3, static_cast<int>(t));
  const float f = t - i;
  std::array<std::uint8_t, 3> c{};
  for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::lround(stops[i][k] * (1 - f) + stops[i + 1][k] * f));
  return c;
}

std::string format_figures(const EngineFigures& f, float h_max) {
  return fmt::format(
      "samples {}  views {}  unseen |U| {} ({:.1f} %)\n"
      "h: mean {:.3f}  q05 {:.3f}  q25 {:.3f}  median {:.3f}  q75 {:.3f}  q95 {:.3f}\n"
      "h >= {:g}: {:.1f} %   h >= 1: {:.1f} %   objective O {:.6g}",
      f.num_samples, f.num_active_views, f.num_unseen, 100 * f.fraction_unseen, f.mean_h, f.h_quantiles[0],
      f.h_quantiles[1], f.h_quantiles[2], f.h_quantiles[3], f.h_quantiles[4], h_max, 100 * f.fraction_h_ge_hmax,
      100 * f.fraction_h_ge_1, f.objective);
}

nlohmann::json write_evaluation_outputs(const std::filesystem::path& dir, const std::string& prefix,
                                        const SampleSet& samples, std::span<const float> h, float h_max) {
  if (h.size() != samples.size()) throw Error("write_evaluation_outputs: one value per sample expected");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("cannot create output directory " + dir.string() + ": " + ec.message());
  // The samples' own arrays, not a copy: at city size they are gigabytes.
  std::vector<Eigen::Matrix<std::uint8_t, 3, 1>> colors;
  colors.reserve(h.size());
  for (float v : h) {
    const auto c = reconstructability_color(v, 3.0f);
    colors.emplace_back(c[0], c[1], c[2]);
  }
  PointCloudView cloud;
  cloud.positions = samples.positions;
  cloud.normals = samples.normals;
  cloud.colors = colors;
  cloud.values = h;
  cloud.value_name = "reconstructability";
  const auto ply = dir / (prefix + "samples.ply");
  write_point_cloud_ply(ply, cloud);
  const HistogramPlot plot{.title = "Reconstructability h of " + std::to_string(h.size()) + " samples",
                           .x_label = "h",
                           .lo = 0.0,
                           .hi = std::max(2.0 * h_max, 1.0),
                           .bins = 40,
                           .marker = h_max,
                           .marker_label = "h_max"};
  const auto svg = dir / (prefix + "h_histogram.svg");
  write_histogram_svg(svg, h, plot);
  return {{"samples_ply", ply.string()}, {"h_histogram_svg", svg.string()}};
}

}  // namespace reconplan
