// libFuzzer target: read_plan_files, what `reconplan export` reads back from a finished plan (the
// reader that had the heap-use-after-free on an unexpected JSON shape). The first byte picks the
// fuzzed file: even, trajectory.json (no georeference.json, so the trajectory's own georeference
// or geodetic origin gives the frame); odd, georeference.json beside a valid empty trajectory.
// views.csv is fixed: eight views, so trajectory view indices 0-7 are valid.
#include <cstdint>
#include <filesystem>

#include "reconplan/mission/plan_files.h"
#include "reconplan/util/error.h"
#include "fuzz_input_file.h"

namespace {

const char* const kEmptyTrajectory =
    R"({"format": "reconplan-trajectory", "version": 1, "home": [0, 0, 0], "distance_m": 0, "duration_s": 0, )"
    R"("images": 0, "flights": []})";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using reconplan::fuzz::write_file;
  if (size < 1) return 0;
  static const std::filesystem::path dir = reconplan::fuzz::plan_dir_with_eight_views("plan");
  const char* body = reinterpret_cast<const char*>(data + 1);
  if (data[0] % 2) {
    write_file(dir / "trajectory.json", kEmptyTrajectory);
    write_file(dir / "georeference.json", body, size - 1);
  } else {
    std::error_code ec;
    std::filesystem::remove(dir / "georeference.json", ec);
    write_file(dir / "trajectory.json", body, size - 1);
  }
  try {
    reconplan::PlanMissionOptions mission;
    reconplan::read_plan_files(dir, mission);
  } catch (const reconplan::InputError&) {}
  return 0;
}
