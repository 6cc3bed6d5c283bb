// libFuzzer target: read_plan_files, what `reconplan export` reads back from a finished plan (the
// reader that had the heap-use-after-free on an unexpected JSON shape). The first byte picks the
// fuzzed file: even, trajectory.json (no georeference.json, so the trajectory's own georeference
// or geodetic origin gives the frame); odd, georeference.json beside a valid empty trajectory.
// views.csv is fixed: eight views, so trajectory view indices 0-7 are valid.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "reconplan/mission/plan_files.h"
#include "reconplan/util/error.h"

namespace {

namespace fs = std::filesystem;

const char* const kViewsCsv =
    "id,x,y,z,yaw_deg,pitch_deg\n0,-20,-20,25,0,-90\n1,0,-20,25,0,-90\n2,20,-20,25,0,-90\n3,-20,0,25,0,-90\n"
    "4,0,0,25,0,-90\n5,20,0,25,0,-90\n6,-20,20,25,0,-90\n7,0,20,25,0,-90\n";
const char* const kEmptyTrajectory =
    R"({"format": "reconplan-trajectory", "version": 1, "home": [0, 0, 0], "distance_m": 0, "duration_s": 0, )"
    R"("images": 0, "flights": []})";

void write(const fs::path& path, const char* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
  if (!out) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const fs::path dir = [] {
    const fs::path base = fs::exists("/dev/shm") ? "/dev/shm" : "/tmp";
    const fs::path d = base / ("reconplan-fuzz-plan-" + std::to_string(::getpid()));
    fs::create_directories(d);
    write(d / "views.csv", kViewsCsv, std::char_traits<char>::length(kViewsCsv));
    return d;
  }();
  const char* body = reinterpret_cast<const char*>(data + 1);
  if (data[0] % 2) {
    write(dir / "trajectory.json", kEmptyTrajectory, std::char_traits<char>::length(kEmptyTrajectory));
    write(dir / "georeference.json", body, size - 1);
  } else {
    std::error_code ec;
    fs::remove(dir / "georeference.json", ec);
    write(dir / "trajectory.json", body, size - 1);
  }
  try {
    reconplan::PlanMissionOptions mission;
    reconplan::read_plan_files(dir, mission);
  } catch (const reconplan::InputError&) {}
  return 0;
}
