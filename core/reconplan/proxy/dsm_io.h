#pragma once
// Digital surface model rasters through GDAL (GeoTIFF and every other raster format GDAL reads),
// keeping the georeference. GDAL stays an implementation detail of this module.
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "reconplan/proxy/georeference.h"
#include "reconplan/proxy/height_map.h"

namespace reconplan::proxy {

struct DsmRaster {
  int width = 0, height = 0;
  /// GDAL's affine transform: x = g0 + col·g1 + row·g2, y = g3 + col·g4 + row·g5 (pixel corners).
  std::array<double, 6> geotransform{};
  std::vector<float> values;      ///< band 1, row-major from the top row; NaN where no data
  Georeference georeference;      ///< epsg / wkt of the raster (origin left at zero)
  std::size_t nodata_pixels = 0;

  /// Horizontal size of one pixel in CRS units (metres).
  double pixel_size() const;
  /// CRS coordinates of the centre of pixel (col, row).
  Vec2d pixel_center(int col, int row) const;
};

/// Reads band 1 of a raster. Throws InputError (with the path and a hint) if the file cannot be
/// opened, has no geotransform ("no georeference"), is in a geographic CRS (degrees) or a CRS whose
/// units are not metres, or has more than max_pixels pixels.
DsmRaster read_dsm(const std::filesystem::path& path, std::int64_t max_pixels = 200'000'000);

/// Writes a height map as a north-up single-band float GeoTIFF (NaN = no data), in the CRS of
/// `georeference` (local coordinates shifted back by its origin). Throws Error on failure.
void write_dsm_geotiff(const std::filesystem::path& path, const HeightMap& map, const Georeference& georeference);

}  // namespace reconplan::proxy
