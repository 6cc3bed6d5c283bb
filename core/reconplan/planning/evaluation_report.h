#pragma once
// The figures of a view set and their outputs, shared by `reconplan evaluate` and the pipeline
// (initial network before, optimized views after): summary JSON, terminal lines, the samples as
// a PLY coloured by h clamped to [0, 3] as in the paper's Fig. 10 (with h as a float property),
// and a histogram of h as SVG.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "reconplan/engine/backend.h"
#include "reconplan/geometry/samples.h"

namespace reconplan {

/// Colour of a reconstructability value: h clamped to [0, h_clamp] through a viridis-like map
/// (dark violet = 0, yellow = h_clamp).
std::array<std::uint8_t, 3> reconstructability_color(float h, float h_clamp = 3.0f);

/// Lines for the terminal: |U|, mean and quantiles of h, fractions, O.
std::string format_figures(const EngineFigures& figures, float h_max);

/// Writes `<prefix>samples.ply` and `<prefix>h_histogram.svg` into `dir`; returns their paths in JSON.
nlohmann::json write_evaluation_outputs(const std::filesystem::path& dir, const std::string& prefix,
                                        const SampleSet& samples, std::span<const float> h, float h_max);

}  // namespace reconplan
