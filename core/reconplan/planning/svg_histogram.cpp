#include "reconplan/planning/svg_histogram.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "reconplan/util/error.h"

namespace reconplan {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks.
double nice_step(double range, int target) {
  const double raw = range / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

}  // namespace

std::string histogram_svg(std::span<const float> values, const HistogramPlot& plot) {
  if (!(plot.hi > plot.lo) || plot.bins < 1) throw Error("histogram_svg: need hi > lo and at least one bin");
  std::vector<std::size_t> counts(static_cast<std::size_t>(plot.bins), 0);
  for (float v : values) {
    if (!std::isfinite(v)) continue;
    const double t = (v - plot.lo) / (plot.hi - plot.lo) * plot.bins;
    counts[static_cast<std::size_t>(std::clamp(static_cast<int>(std::floor(t)), 0, plot.bins - 1))]++;
  }
  const std::size_t max_count = std::max<std::size_t>(1, *std::max_element(counts.begin(), counts.end()));
  const double width = 720, height = 420, left = 80, right = 20, top = 40, bottom = 60;
  const double pw = width - left - right, ph = height - top - bottom;
  auto x_of = [&](double v) { return left + (v - plot.lo) / (plot.hi - plot.lo) * pw; };
  auto y_of = [&](double c) { return top + ph - c / max_count * ph; };

  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << ' ' << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << width / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" << escape(plot.title)
    << "</text>\n";
  const double bw = pw / plot.bins;
  for (int b = 0; b < plot.bins; ++b) {
    const double y = y_of(double(counts[b]));
    s << "<rect x=\"" << left + b * bw + 0.5 << "\" y=\"" << y << "\" width=\"" << std::max(0.5, bw - 1.0)
      << "\" height=\"" << top + ph - y << "\" fill=\"#3b75af\"><title>" << counts[b] << "</title></rect>\n";
  }
  // Axes and ticks.
  s << "<line x1=\"" << left << "\" y1=\"" << top + ph << "\" x2=\"" << left + pw << "\" y2=\"" << top + ph
    << "\" stroke=\"black\"/>\n";
  s << "<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left << "\" y2=\"" << top + ph
    << "\" stroke=\"black\"/>\n";
  const double xs = nice_step(plot.hi - plot.lo, 8);
  for (double v = std::ceil(plot.lo / xs) * xs; v <= plot.hi + 1e-9; v += xs) {
    s << "<line x1=\"" << x_of(v) << "\" y1=\"" << top + ph << "\" x2=\"" << x_of(v) << "\" y2=\"" << top + ph + 5
      << "\" stroke=\"black\"/><text x=\"" << x_of(v) << "\" y=\"" << top + ph + 18 << "\" text-anchor=\"middle\">"
      << v << "</text>\n";
  }
  const double ys = nice_step(double(max_count), 5);
  for (double c = 0; c <= max_count + 1e-9; c += ys) {
    s << "<line x1=\"" << left - 5 << "\" y1=\"" << y_of(c) << "\" x2=\"" << left << "\" y2=\"" << y_of(c)
      << "\" stroke=\"black\"/><text x=\"" << left - 8 << "\" y=\"" << y_of(c) + 4 << "\" text-anchor=\"end\">"
      << static_cast<long long>(c) << "</text>\n";
  }
  s << "<text x=\"" << left + pw / 2 << "\" y=\"" << height - 15 << "\" text-anchor=\"middle\">"
    << escape(plot.x_label) << " (last bin: &#8805; " << plot.hi << ")</text>\n";
  s << "<text x=\"18\" y=\"" << top + ph / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 18 " << top + ph / 2
    << ")\">" << escape(plot.y_label) << "</text>\n";
  if (plot.marker) {
    const double x = x_of(std::clamp(*plot.marker, plot.lo, plot.hi));
    s << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << top + ph
      << "\" stroke=\"#c0392b\" stroke-dasharray=\"6,4\"/><text x=\"" << x - 4 << "\" y=\"" << top + 14
      << "\" text-anchor=\"end\" fill=\"#c0392b\">" << escape(plot.marker_label) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

void write_histogram_svg(const std::filesystem::path& path, std::span<const float> values, const HistogramPlot& plot) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot write " + path.string() + ": check that the directory exists and is writable");
  out << histogram_svg(values, plot);
  out.close();  // a small file reaches the disk only here
  if (!out) throw InputError("writing " + path.string() + " failed (disk full?)");
}

}  // namespace reconplan
