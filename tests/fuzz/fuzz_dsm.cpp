// libFuzzer target: read_dsm, the DSM raster proxy's input through GDAL (GeoTIFF, Esri ASCII
// grids and every other raster GDAL identifies), with reconplan's checks of size, geotransform,
// CRS and no-data around it. GDAL itself is not instrumented (it is fuzzed upstream, OSS-Fuzz):
// this target is for what reconplan does with what GDAL returns. The first byte picks the file's
// extension (.tif, .asc, .xyz; GDAL identifies most formats by content); the rest is the file.
#include <cstdint>
#include <string_view>
#include <vector>

#include <cpl_conv.h>

#include "reconplan/proxy/dsm_io.h"
#include "reconplan/util/error.h"
#include "fuzz_input_file.h"

namespace {

// Only memory in use is a finding here, not address space reserved. GDAL's drivers reserve buffers
// sized from the header while they open a file, before read_dsm can look at the raster's size:
// a raw format's line buffer is width × pixel size (CI's 20-s stage found a 120-byte CTable2 grid
// header of 151,587,081 × 825,241,648 pixels, a 6.5 GB malloc). That memory is never touched (peak
// RSS 226 MB for a 1.2 GB one) and read_dsm refuses the raster by its size right after the open;
// where the reservation cannot be had, malloc returns null and GDAL fails the open, as on a user's
// machine (the runners set allocator_may_return_null=1). libFuzzer's -malloc_limit_mb, which
// defaults to the 2 GB -rss_limit_mb, would report the reservation itself; it is raised for this
// target only, and -rss_limit_mb still stops any input that uses more than 2 GB.
char kMallocLimit[] = "-malloc_limit_mb=1048576";

/// Appends kMallocLimit to libFuzzer's arguments (it parses them after LLVMFuzzerInitialize)
/// unless they set a malloc limit already (a user's, or the one fork mode's workers inherit).
void raise_malloc_limit(int* argc, char*** argv) {
  static std::vector<char*> args;
  args.assign(*argv, *argv + *argc);
  for (const char* arg : args)
    if (std::string_view(arg).starts_with("-malloc_limit_mb=")) return;
  args.push_back(kMallocLimit);
  args.push_back(nullptr);
  *argc = static_cast<int>(args.size()) - 1;
  *argv = args.data();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  // No sidecar files: GDAL would otherwise look for (and write) .aux.xml and world files beside
  // the input, and list /dev/shm for them on every open.
  CPLSetConfigOption("GDAL_PAM_ENABLED", "NO");
  CPLSetConfigOption("GDAL_DISABLE_READDIR_ON_OPEN", "EMPTY_DIR");
  raise_malloc_limit(argc, argv);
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
