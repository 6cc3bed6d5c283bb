// libFuzzer target: read_geofence, the GeoJSON geofence of a height_map airspace
// (airspace.geofence_file), then the queries the airspace makes of what it read. The first byte
// picks the georeference: local metres, or a UTM origin (easting 5·10⁵, northing 5·10⁶) that the
// reader subtracts; the rest is the file.
#include <cstdint>

#include "reconplan/proxy/geofence.h"
#include "reconplan/util/error.h"
#include "fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto path = reconplan::fuzz::write_input(data + 1, size - 1, ".geojson");
  reconplan::proxy::Georeference georeference;
  if (data[0] % 2) georeference.origin = reconplan::Vec3d(500000.0, 5000000.0, 0.0);
  try {
    const reconplan::proxy::Geofence fence = reconplan::proxy::read_geofence(path, georeference);
    // The polygons as read must be safe to query (degenerate rings, huge coordinates).
    for (const reconplan::Vec2d p :
         {reconplan::Vec2d(0, 0), reconplan::Vec2d(3.5, -7.25), reconplan::Vec2d(1e6, 1e6)}) {
      (void)fence.allows(p);
      (void)fence.clearance(p);
      (void)fence.allows_segment(p, reconplan::Vec2d(1, 1));
    }
  } catch (const reconplan::InputError&) {}
  return 0;
}
