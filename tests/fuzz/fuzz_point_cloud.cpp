// libFuzzer target: read_point_cloud_ply (PLY without faces: the point-cloud proxy's input).
#include <cstdint>

#include "fuzz_input_file.h"
#include "reconplan/geometry/mesh_io.h"
#include "reconplan/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = reconplan::fuzz::write_input(data, size, ".ply");
  try {
    reconplan::read_point_cloud_ply(path);
  } catch (const reconplan::InputError&) {
  }
  return 0;
}
