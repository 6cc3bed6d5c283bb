// libFuzzer target: read_dsm, the DSM raster proxy's input through GDAL (GeoTIFF, Esri ASCII
// grids and every other raster GDAL identifies), with reconplan's checks of size, geotransform,
// CRS and no-data around it. GDAL itself is not instrumented (it is fuzzed upstream, OSS-Fuzz):
// this target is for what reconplan does with what GDAL returns. The first byte picks the file's
// extension (.tif, .asc, .xyz; GDAL identifies most formats by content); the rest is the file.
#include <cstdint>

#include <cpl_conv.h>

#include "reconplan/proxy/dsm_io.h"
#include "reconplan/util/error.h"
#include "fuzz_input_file.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // No sidecar files: GDAL would otherwise look for (and write) .aux.xml and world files beside
  // the input, and list /dev/shm for them on every open.
  CPLSetConfigOption("GDAL_PAM_ENABLED", "NO");
  CPLSetConfigOption("GDAL_DISABLE_READDIR_ON_OPEN", "EMPTY_DIR");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const extensions[] = {".tif", ".asc", ".xyz"};
  const auto path = reconplan::fuzz::write_input(data + 1, size - 1, extensions[data[0] % 3]);
  try {
    // A smaller pixel limit than the default 2·10⁸ keeps each run fast; the limit's own check is
    // a unit test (DsmIo tests).
    reconplan::proxy::read_dsm(path, 4'000'000);
  } catch (const reconplan::InputError&) {}
  return 0;
}
