#pragma once
// report.html: one self-contained page (no network, no server) that shows a plan: the scene or
// proxy mesh, the samples coloured by reconstructability h (initial and optimized), the views'
// frusta and the flights in WebGL (three.js); a map when the plan is georeferenced; the summary,
// a flights table and the plots. Data travel as base64 binary buffers, thinned for display to
// the budgets below so that plans of 10,000 views and millions of samples open in seconds.
#include <cstddef>
#include <filesystem>

#include "reconplan/report/map_layer.h"
#include "reconplan/report/plan_outputs.h"

namespace reconplan::report {

struct ReportOptions {
  std::size_t max_display_samples = 250'000;
  std::size_t max_display_triangles = 400'000;
  std::size_t max_display_path_points = 200'000;
  MapLayerOptions map;
};

/// Reads the plan's outputs in `output_dir` and writes `output_dir`/report.html; returns its path.
/// Throws InputError (no plan there, unreadable files) or Error (cannot write).
std::filesystem::path write_plan_report(const std::filesystem::path& output_dir, const ReportOptions& options = {});

}  // namespace reconplan::report
