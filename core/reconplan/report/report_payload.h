#pragma once
// What the page gets: one JSON object (summary, config, flights table, map, plots, buffer
// layout) and typed binary buffers (positions as float32 relative to a display origin, h as
// uint8 over the colour map's range, indices as uint32), all thinned to the display budgets.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/report/plan_outputs.h"
#include "reconplan/report/plan_report.h"

namespace reconplan::report {

struct TypedBuffer {
  std::string name;
  std::string type;  ///< the page's typed array: f32, u32, u16, u8 or i8
  std::vector<std::byte> bytes;
};

struct ReportPayload {
  nlohmann::json meta;
  std::vector<TypedBuffer> buffers;
};

/// h ↦ uint8 in the page: round(clamp(h / kReportHClamp, 0, 1) · 255), the colour map of samples.ply.
inline constexpr float kReportHClamp = 3.0f;

ReportPayload build_report_payload(const PlanOutputs& outputs, const ReportOptions& options);

}  // namespace reconplan::report
