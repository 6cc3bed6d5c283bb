// libFuzzer target: read_area_of_interest, the GeoJSON polygon that limits a proxy
// (proxy.area_of_interest), then the queries the proxy makes of it. The first byte picks the
// georeference: local metres, or UTM 32N around easting 5·10⁵, northing 5·10⁶ (polygons in
// longitude/latitude are then transformed with PROJ); the rest is the file.
#include <cstdint>

#include "reconplan/proxy/area_of_interest.h"
#include "reconplan/util/error.h"
#include "fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto path = reconplan::fuzz::write_input(data + 1, size - 1, ".geojson");
  reconplan::proxy::Georeference georeference;
  if (data[0] % 2) {
    georeference.epsg = 32632;
    georeference.origin = reconplan::Vec3d(500000.0, 5000000.0, 0.0);
  }
  try {
    const reconplan::proxy::AreaOfInterest area = reconplan::proxy::read_area_of_interest(path, georeference);
    (void)area.contains(reconplan::Vec2d(0, 0));
    (void)area.contains(reconplan::Vec2d(12.5, -3.0));
    (void)area.area_m2();
  } catch (const reconplan::InputError&) {}
  return 0;
}
