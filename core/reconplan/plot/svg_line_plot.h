#pragma once
// A small self-contained SVG line plot (no plotting dependency): one or more named series over a
// shared x axis, with axes, ticks, a legend and optional log-scaled y. Used for the objective over
// iterations of a plan and for the ablation sweep plots.
#include <filesystem>
#include <string>
#include <vector>

namespace reconplan {

struct LineSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;   ///< same length as x; non-finite points are skipped
  bool markers = false;    ///< draw a dot at every point
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_y = false;      ///< log10 y axis (non-positive values are skipped)
  std::vector<LineSeries> series;
};

/// The SVG text. Throws Error if no series has a finite point.
std::string line_plot_svg(const LinePlot& plot);
/// Writes line_plot_svg to a file; throws InputError if it cannot be written.
void write_line_plot_svg(const std::filesystem::path& path, const LinePlot& plot);

}  // namespace reconplan
