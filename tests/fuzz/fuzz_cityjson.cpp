// libFuzzer target: the CityJSON reader (vertices, transform, boundaries, LoD selection).
#include <cstdint>

#include "fuzz_input_file.h"
#include "reconplan/proxy/cityjson_reader.h"
#include "reconplan/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = reconplan::fuzz::write_input(data, size, ".json");
  try {
    reconplan::proxy::read_cityjson(path, {});
  } catch (const reconplan::InputError&) {
  }
  return 0;
}
