// libFuzzer target: read_mesh on OBJ, OFF and PLY (ASCII and binary). The first byte picks the
// format; the rest is the file. Any InputError is a correct answer; a crash, a sanitizer report,
// a hang or another exception type is a bug.
#include <cstdint>

#include "fuzz_input_file.h"
#include "reconplan/io/mesh_io.h"
#include "reconplan/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const extensions[] = {".obj", ".off", ".ply"};
  const auto path = reconplan::fuzz::write_input(data + 1, size - 1, extensions[data[0] % 3]);
  try {
    reconplan::read_mesh(path);
  } catch (const reconplan::InputError&) {
  }
  return 0;
}
