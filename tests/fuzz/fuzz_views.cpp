// libFuzzer target: the view readers (CSV and JSON), from memory. The first byte picks the format.
#include <cstdint>
#include <sstream>
#include <string>

#include "reconplan/io/view_io.h"
#include "reconplan/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  try {
    if (data[0] % 2) reconplan::read_views_csv(in, "fuzz.csv");
    else reconplan::read_views_json(in, "fuzz.json");
  } catch (const reconplan::InputError&) {
  }
  return 0;
}
