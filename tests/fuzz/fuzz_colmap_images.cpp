// libFuzzer target: read_colmap_image_centers, the COLMAP images.txt of a reconstruction that
// `reconplan evaluate-reconstruction` aligns to the ground truth. The whole input is the file.
#include <cstdint>

#include "reconplan/benchmark/colmap_model.h"
#include "reconplan/util/error.h"
#include "fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = reconplan::fuzz::write_input(data, size, ".txt");
  try {
    for (const reconplan::ColmapImageCenter& image : reconplan::read_colmap_image_centers(path))
      (void)reconplan::rendered_image_index(image.name);
  } catch (const reconplan::InputError&) {}
  return 0;
}
