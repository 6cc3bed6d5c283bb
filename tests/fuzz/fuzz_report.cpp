// libFuzzer target: read_plan_outputs and build_report_payload, what `reconplan report` reads from
// a plan directory and makes of it (summary.json: engine figures, georeference, geodetic origin,
// geofence file; trajectory.json: flights, views' flight order, path buffers). The first byte
// picks the fuzzed file: even, summary.json beside a fixed trajectory; odd, trajectory.json
// beside a fixed summary. views.csv is fixed (eight views); no mesh or sample files, so each
// run stays in milliseconds (their readers have their own targets).
#include <cstdint>
#include <filesystem>

#include "reconplan/report/plan_report.h"
#include "reconplan/report/report_payload.h"
#include "reconplan/util/error.h"
#include "fuzz_input_file.h"

namespace {

const char* const kSummary =
    R"({"command": "plan", "status": "complete", "results": {"engine": {"max_distance_m": 50}}})";
const char* const kTrajectory =
    R"({"format": "reconplan-trajectory", "version": 1, "home": [0, 0, 5], "distance_m": 40, "duration_s": 30, )"
    R"("images": 2, "flights": [{"views": [0, 4], "distance_m": 40, "duration_s": 30, "images": 2, "waypoints": [], )"
    R"("samples": [[0, 0, 5, 0, -90, 0, -1], [-20, -20, 25, 0, -90, 30, 0], [0, 0, 25, 0, -90, 40, 4]]}]})";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using reconplan::fuzz::write_file;
  if (size < 1) return 0;
  static const std::filesystem::path dir = reconplan::fuzz::plan_dir_with_eight_views("report");
  const char* body = reinterpret_cast<const char*>(data + 1);
  write_file(dir / "summary.json", data[0] % 2 ? kSummary : std::string(body, size - 1));
  write_file(dir / "trajectory.json", data[0] % 2 ? std::string(body, size - 1) : kTrajectory);
  try {
    const reconplan::report::PlanOutputs outputs = reconplan::report::read_plan_outputs(dir);
    reconplan::report::build_report_payload(outputs, reconplan::report::ReportOptions());
  } catch (const reconplan::InputError&) {}
  return 0;
}
