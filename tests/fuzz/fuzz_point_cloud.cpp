// libFuzzer target: read_point_cloud, the point-cloud proxy's input: PLY (ASCII, binary LE/BE,
// float or double) and LAS 1.0-1.4, chosen by the file's content. The first byte picks the file's
// extension (.ply or .las); the rest is the file.
#include <cstdint>

#include "fuzz_input_file.h"
#include "reconplan/io/point_cloud_io.h"
#include "reconplan/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto path = reconplan::fuzz::write_input(data + 1, size - 1, data[0] % 2 ? ".las" : ".ply");
  try {
    reconplan::read_point_cloud(path);
  } catch (const reconplan::InputError&) {
  }
  return 0;
}
