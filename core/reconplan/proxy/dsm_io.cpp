#include "reconplan/proxy/dsm_io.h"

#include <cmath>
#include <memory>
#include <mutex>

#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <spdlog/spdlog.h>

#include "reconplan/util/error.h"

namespace reconplan::proxy {
namespace {

void register_gdal() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

/// Silences GDAL's own stderr printing while alive; the last message is kept for our errors.
struct QuietGdal {
  QuietGdal() {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~QuietGdal() { CPLPopErrorHandler(); }
  static std::string last_message() {
    const char* msg = CPLGetLastErrorMsg();
    return msg && *msg ? std::string(" (GDAL: ") + msg + ")" : std::string();
  }
};

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

}  // namespace

double DsmRaster::pixel_size() const {
  return std::sqrt(std::abs(geotransform[1] * geotransform[5] - geotransform[2] * geotransform[4]));
}

Vec2d DsmRaster::pixel_center(int col, int row) const {
  const double c = col + 0.5, r = row + 0.5;
  return {geotransform[0] + c * geotransform[1] + r * geotransform[2],
          geotransform[3] + c * geotransform[4] + r * geotransform[5]};
}

DsmRaster read_dsm(const std::filesystem::path& path, std::int64_t max_pixels) {
  register_gdal();
  QuietGdal quiet;
  const std::string name = path.string();
  if (!std::filesystem::exists(path)) throw InputError(name + ": DSM raster not found");
  DatasetPtr dataset(static_cast<GDALDataset*>(GDALOpen(name.c_str(), GA_ReadOnly)));
  if (!dataset) throw InputError(name + ": not a raster GDAL can read" + QuietGdal::last_message());
  if (dataset->GetRasterCount() < 1) throw InputError(name + ": the raster has no bands");

  DsmRaster raster;
  raster.width = dataset->GetRasterXSize();
  raster.height = dataset->GetRasterYSize();
  if (raster.width < 2 || raster.height < 2)
    throw InputError(name + ": a DSM needs at least 2x2 pixels, got " + std::to_string(raster.width) + "x" +
                     std::to_string(raster.height));
  if (static_cast<std::int64_t>(raster.width) * raster.height > max_pixels)
    throw InputError(name + ": " + std::to_string(raster.width) + "x" + std::to_string(raster.height) +
                     " pixels is more than max_cells = " + std::to_string(max_pixels) +
                     "; downsample it first (gdalwarp -tr <metres> <metres>) or raise max_cells");
  if (dataset->GetGeoTransform(raster.geotransform.data()) != CE_None)
    throw InputError(name + ": the raster has no georeference (no geotransform); assign one, e.g. "
                            "gdal_translate -a_srs EPSG:<code> -a_ullr <ulx> <uly> <lrx> <lry> in.tif out.tif");
  if (!(raster.pixel_size() > 0)) throw InputError(name + ": the geotransform is degenerate (zero pixel size)");

  if (const OGRSpatialReference* srs = dataset->GetSpatialRef(); srs && !srs->IsEmpty()) {
    if (srs->IsGeographic())
      throw InputError(name + ": the raster is in a geographic CRS (degrees); reproject it to a projected CRS "
                              "in metres first, e.g. gdalwarp -t_srs EPSG:326<zone> in.tif out.tif");
    if (std::abs(srs->GetLinearUnits() - 1.0) > 1e-9)
      throw InputError(name + ": the raster's CRS units are not metres (1 unit = " +
                       std::to_string(srs->GetLinearUnits()) + " m); reproject it to a CRS in metres");
    char* wkt = nullptr;
    const char* options[] = {"FORMAT=WKT2_2018", nullptr};
    if (srs->exportToWkt(&wkt, options) == OGRERR_NONE && wkt) raster.georeference.wkt = wkt;
    CPLFree(wkt);
    OGRSpatialReference copy(*srs);
    if (copy.GetAuthorityCode(nullptr) == nullptr) copy.AutoIdentifyEPSG();
    const char* authority = copy.GetAuthorityName(nullptr);
    const char* code = copy.GetAuthorityCode(nullptr);
    if (authority && code && std::string(authority) == "EPSG") raster.georeference.epsg = std::atoi(code);
    raster.georeference.crs_name = raster.georeference.epsg ? "EPSG:" + std::to_string(raster.georeference.epsg)
                                                            : std::string(srs->GetName() ? srs->GetName() : "");
  } else {
    spdlog::warn("{}: the raster has a geotransform but no CRS; outputs cannot be converted to latitude/longitude",
                 name);
  }

  GDALRasterBand* band = dataset->GetRasterBand(1);
  raster.values.resize(static_cast<std::size_t>(raster.width) * raster.height);
  if (band->RasterIO(GF_Read, 0, 0, raster.width, raster.height, raster.values.data(), raster.width, raster.height,
                     GDT_Float32, 0, 0) != CE_None)
    throw InputError(name + ": reading band 1 failed" + QuietGdal::last_message());
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  for (float& v : raster.values)
    if (!std::isfinite(v) || (has_nodata && static_cast<double>(v) == static_cast<double>(static_cast<float>(nodata)))) {
      v = std::numeric_limits<float>::quiet_NaN();
      ++raster.nodata_pixels;
    }
  return raster;
}

void write_dsm_geotiff(const std::filesystem::path& path, const HeightMap& map, const Georeference& georeference) {
  register_gdal();
  QuietGdal quiet;
  const std::string name = path.string();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!driver) throw Error("GDAL has no GTiff driver");
  const char* options[] = {"COMPRESS=DEFLATE", "TILED=YES", nullptr};
  DatasetPtr dataset(driver->Create(name.c_str(), map.width, map.height, 1, GDT_Float32, const_cast<char**>(options)));
  if (!dataset) throw Error(name + ": cannot create GeoTIFF" + QuietGdal::last_message());
  double gt[6] = {map.origin.x() + georeference.origin.x(), map.cell_size, 0.0,
                  map.max_y() + georeference.origin.y(), 0.0, -map.cell_size};
  dataset->SetGeoTransform(gt);
  OGRSpatialReference srs;
  if ((!georeference.wkt.empty() && srs.importFromWkt(georeference.wkt.c_str()) == OGRERR_NONE) ||
      (georeference.epsg != 0 && srs.importFromEPSG(georeference.epsg) == OGRERR_NONE))
    dataset->SetSpatialRef(&srs);
  GDALRasterBand* band = dataset->GetRasterBand(1);
  band->SetNoDataValue(std::numeric_limits<double>::quiet_NaN());
  std::vector<float> row(static_cast<std::size_t>(map.width));
  for (int r = 0; r < map.height; ++r) {
    const int j = map.height - 1 - r;  // the first raster row is the northern edge
    for (int i = 0; i < map.width; ++i) row[i] = static_cast<float>(map.at(i, j) + georeference.origin.z());
    if (band->RasterIO(GF_Write, 0, r, map.width, 1, row.data(), map.width, 1, GDT_Float32, 0, 0) != CE_None)
      throw Error(name + ": writing the GeoTIFF failed" + QuietGdal::last_message());
  }
}

}  // namespace reconplan::proxy
