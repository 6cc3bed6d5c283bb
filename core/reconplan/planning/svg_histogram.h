#pragma once
// A small self-contained SVG histogram (no plotting dependency): bars, axes with ticks, a title
// and an optional vertical marker (e.g. at h_max).
#include <filesystem>
#include <optional>
#include <span>
#include <string>

namespace reconplan {

struct HistogramPlot {
  std::string title;
  std::string x_label;
  std::string y_label = "samples";
  double lo = 0.0, hi = 1.0;          ///< range of the bins; values ≥ hi go into the last bin
  int bins = 30;
  std::optional<double> marker;       ///< vertical dashed line at this value
  std::string marker_label;
};

/// The SVG text. Values below lo go into the first bin; non-finite values are ignored.
std::string histogram_svg(std::span<const float> values, const HistogramPlot& plot);
/// Writes histogram_svg to a file; throws InputError if it cannot be written.
void write_histogram_svg(const std::filesystem::path& path, std::span<const float> values, const HistogramPlot& plot);

}  // namespace reconplan
