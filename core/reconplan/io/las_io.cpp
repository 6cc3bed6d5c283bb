#include "reconplan/io/las_io.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "reconplan/geometry/local_frame.h"
#include "reconplan/util/error.h"
#include "reconplan/util/file_format.h"

namespace reconplan {
namespace {

// Offsets in the public header block (LAS 1.4 R15, table 3; 1.0–1.3 share the first 227 bytes).
constexpr std::size_t kVersionMajor = 24, kVersionMinor = 25, kHeaderSize = 94, kOffsetToPoints = 96,
                      kNumVlrs = 100, kPointFormat = 104, kRecordLength = 105, kLegacyCount = 107,
                      kScale = 131, kOffset = 155, kBounds = 179, kFirstEvlr = 235, kNumEvlrs = 243,
                      kCount14 = 247;
constexpr std::size_t kMinHeader = 227, kHeader14 = 375, kVlrHeader = 54, kEvlrHeader = 60;
// Shortest record of each point data record format 0..10, and where its RGB starts (0: none).
constexpr std::array<std::size_t, 11> kMinRecord = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
constexpr std::array<std::size_t, 11> kRgbOffset = {0, 0, 20, 28, 0, 28, 0, 30, 30, 0, 30};
constexpr std::uint16_t kWktRecord = 2112, kGeoKeyRecord = 34735;
constexpr std::uint16_t kProjectedCrsKey = 3072, kGeographicCrsKey = 2048, kVerticalCrsKey = 4096;
// Points are read in blocks of this many bytes, so a city-size file is never read whole.
constexpr std::size_t kBlockBytes = 8u << 20;

template <class T>
T get(const char* bytes) {  // LAS is little endian
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    auto* b = reinterpret_cast<unsigned char*>(&value);
    std::reverse(b, b + sizeof(T));
  }
  return value;
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& message) {
  throw InputError(path.string() + ": " + message);
}

class LasFile {
 public:
  explicit LasFile(const std::filesystem::path& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) fail(path, "cannot open the file for reading (" + std::string(std::strerror(errno)) + ")");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
  }
  std::uint64_t size() const { return size_; }
  /// Exactly `n` bytes at `offset`, or an error saying what was being read.
  std::string read(std::uint64_t offset, std::uint64_t n, const char* what) {
    if (offset > size_ || n > size_ - offset)
      fail(path_, std::string("truncated: the ") + what + " ends at byte " + std::to_string(offset + n) +
                      " but the file has " + std::to_string(size_) + " bytes");
    std::string bytes(static_cast<std::size_t>(n), '\0');
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(offset));
    in_.read(bytes.data(), static_cast<std::streamsize>(n));
    if (!in_) fail(path_, std::string("read error in the ") + what);
    return bytes;
  }

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

/// "EPSG:h", "EPSG:h+v" from a GeoKeyDirectory (GeoTIFF 1.0 keys held as SHORT values).
std::string crs_from_geokeys(std::string_view keys) {
  if (keys.size() < 8) return {};
  const std::size_t count = get<std::uint16_t>(keys.data() + 6);
  int horizontal = 0, vertical = 0;
  for (std::size_t k = 0; k < count && 8 + 8 * (k + 1) <= keys.size(); ++k) {
    const char* entry = keys.data() + 8 + 8 * k;
    const auto id = get<std::uint16_t>(entry), location = get<std::uint16_t>(entry + 2),
               value = get<std::uint16_t>(entry + 6);
    if (location != 0 || value == 0 || value == 32767) continue;  // not a code held inline; user-defined
    if (id == kProjectedCrsKey || (id == kGeographicCrsKey && horizontal == 0)) horizontal = value;
    if (id == kVerticalCrsKey) vertical = value;
  }
  if (horizontal == 0) return {};
  return "EPSG:" + std::to_string(horizontal) + (vertical ? "+" + std::to_string(vertical) : "");
}

/// Keeps the CRS the projection records name: WKT wins over GeoTIFF keys (LAS 1.4 says WKT for
/// formats 6–10, and a file may carry both).
struct CrsRecords {
  std::string wkt, geokeys;
  void take(std::string_view user_id, std::uint16_t record_id, std::string payload) {
    if (user_id.substr(0, 15) != "LASF_Projection") return;
    if (record_id == kWktRecord) wkt = std::string(payload.c_str());  // NUL-terminated
    if (record_id == kGeoKeyRecord) geokeys = std::move(payload);
  }
  std::string crs() const { return !wkt.empty() ? wkt : crs_from_geokeys(geokeys); }
};

}  // namespace

PointCloud read_las(const std::filesystem::path& path) {
  LasFile file(path);
  const std::string header = file.read(0, kMinHeader, "public header block");
  if (header.compare(0, 4, "LASF") != 0) fail(path, "not a LAS file (it does not start with 'LASF')");
  const int major = static_cast<unsigned char>(header[kVersionMajor]);
  const int minor = static_cast<unsigned char>(header[kVersionMinor]);
  const std::string version = std::to_string(major) + "." + std::to_string(minor);
  if (major != 1 || minor > 4) fail(path, "LAS version " + version + " is not supported (1.0 to 1.4 are)");
  if (las_is_compressed(header) || path.extension() == ".laz")
    fail(path, "is LAZ (compressed LAS), which reconplan does not decompress; convert it to LAS first, e.g. "
               "'pdal translate in.laz out.las' or 'laszip -i in.laz -o out.las'");
  const std::uint16_t header_size = get<std::uint16_t>(header.data() + kHeaderSize);
  const std::uint32_t points_offset = get<std::uint32_t>(header.data() + kOffsetToPoints);
  const int format = static_cast<unsigned char>(header[kPointFormat]);
  const std::uint16_t record_length = get<std::uint16_t>(header.data() + kRecordLength);
  if (header_size < kMinHeader) fail(path, "header size " + std::to_string(header_size) + " is below the 227 bytes of LAS 1.0");
  if (points_offset < header_size)
    fail(path, "the point data starts at byte " + std::to_string(points_offset) + ", inside the " +
                   std::to_string(header_size) + "-byte header");
  if (format > 10) fail(path, "point data record format " + std::to_string(format) + " is unknown (LAS 1.4 has 0 to 10)");
  if (record_length < kMinRecord[static_cast<std::size_t>(format)])
    fail(path, "point records of " + std::to_string(record_length) + " bytes are too short for format " +
                   std::to_string(format) + " (at least " + std::to_string(kMinRecord[static_cast<std::size_t>(format)]) + ")");

  const std::string full_header = header_size >= kHeader14 && minor >= 4 ? file.read(0, kHeader14, "LAS 1.4 header") : header;
  std::uint64_t count = get<std::uint32_t>(header.data() + kLegacyCount);
  if (full_header.size() >= kHeader14) {
    const auto count14 = get<std::uint64_t>(full_header.data() + kCount14);
    if (count14 != 0) count = count14;
  }
  Vec3d scale, offset;
  for (int k = 0; k < 3; ++k) {
    scale[k] = get<double>(header.data() + kScale + 8 * k);
    offset[k] = get<double>(header.data() + kOffset + 8 * k);
  }
  if (!scale.allFinite() || !(scale.cwiseAbs().minCoeff() > 0))
    fail(path, "the scale factors (" + std::to_string(scale.x()) + ", " + std::to_string(scale.y()) + ", " +
                   std::to_string(scale.z()) + ") must be finite and non-zero");
  if (!offset.allFinite()) fail(path, "the coordinate offsets are not finite");
  if (count > (file.size() - std::min<std::uint64_t>(points_offset, file.size())) / record_length)
    fail(path, "truncated: the header announces " + std::to_string(count) + " points of " +
                   std::to_string(record_length) + " bytes from byte " + std::to_string(points_offset) +
                   ", but the file has " + std::to_string(file.size()) + " bytes");

  CrsRecords crs;
  std::uint64_t at = header_size;
  const std::uint32_t num_vlrs = get<std::uint32_t>(header.data() + kNumVlrs);
  for (std::uint32_t i = 0; i < num_vlrs; ++i) {
    if (at + kVlrHeader > points_offset) fail(path, "variable-length record " + std::to_string(i) + " runs into the point data");
    const std::string vlr = file.read(at, kVlrHeader, "variable-length record header");
    const auto length = get<std::uint16_t>(vlr.data() + 20);
    if (at + kVlrHeader + length > points_offset)
      fail(path, "variable-length record " + std::to_string(i) + " runs into the point data");
    crs.take(std::string_view(vlr).substr(2, 16), get<std::uint16_t>(vlr.data() + 18),
             file.read(at + kVlrHeader, length, "variable-length record"));
    at += kVlrHeader + length;
  }
  if (full_header.size() >= kHeader14) {
    at = get<std::uint64_t>(full_header.data() + kFirstEvlr);
    const std::uint32_t num_evlrs = get<std::uint32_t>(full_header.data() + kNumEvlrs);
    for (std::uint32_t i = 0; i < num_evlrs && at != 0; ++i) {
      const std::string evlr = file.read(at, kEvlrHeader, "extended variable-length record header");
      const auto length = get<std::uint64_t>(evlr.data() + 20);
      // Only the projection records are read whole; others (waveforms) are skipped.
      const auto record_id = get<std::uint16_t>(evlr.data() + 18);
      if (record_id == kWktRecord || record_id == kGeoKeyRecord) {
        if (length > (1u << 24)) fail(path, "the projection record is " + std::to_string(length) + " bytes long (corrupt?)");
        crs.take(std::string_view(evlr).substr(2, 16), record_id, file.read(at + kEvlrHeader, length, "projection record"));
      }
      if (length > file.size()) break;
      at += kEvlrHeader + length;
    }
  }

  // First pass keeps the raw integers (12 bytes a point, exact); the origin comes from their
  // double bounds, and the one rounding to float happens after the shift.
  std::vector<std::array<std::int32_t, 3>> raw;
  std::vector<std::array<std::uint16_t, 3>> rgb;
  PointCloud cloud;
  raw.reserve(static_cast<std::size_t>(count));
  cloud.classes.reserve(static_cast<std::size_t>(count));
  const std::size_t rgb_at = kRgbOffset[static_cast<std::size_t>(format)];
  if (rgb_at) rgb.reserve(static_cast<std::size_t>(count));
  const std::size_t per_block = std::max<std::size_t>(1, kBlockBytes / record_length);
  for (std::uint64_t first = 0; first < count; first += per_block) {
    const std::uint64_t n = std::min<std::uint64_t>(per_block, count - first);
    const std::string block = file.read(points_offset + first * record_length, n * record_length, "point records");
    for (std::uint64_t i = 0; i < n; ++i) {
      const char* r = block.data() + i * record_length;
      // The withheld flag marks a point as deleted (LAS 1.4 R15, tables 7 and 15): bit 7 of the
      // classification byte in formats 0-5, bit 2 of the classification flags in formats 6-10.
      if (r[15] & (format <= 5 ? 0x80 : 0x04)) {
        ++cloud.withheld;
        continue;
      }
      raw.push_back({get<std::int32_t>(r), get<std::int32_t>(r + 4), get<std::int32_t>(r + 8)});
      cloud.classes.push_back(format <= 5 ? static_cast<std::uint8_t>(r[15] & 0x1F) : static_cast<std::uint8_t>(r[16]));
      if (rgb_at) rgb.push_back({get<std::uint16_t>(r + rgb_at), get<std::uint16_t>(r + rgb_at + 2), get<std::uint16_t>(r + rgb_at + 4)});
    }
  }

  Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  const auto exact = [&](const std::array<std::int32_t, 3>& p) {
    return Vec3d(p[0] * scale.x() + offset.x(), p[1] * scale.y() + offset.y(), p[2] * scale.z() + offset.z());
  };
  for (const auto& p : raw) {
    const Vec3d x = exact(p);
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  // As for the other readers (mesh_format_support.cpp): no place on Earth lies beyond 1e8 m in any frame.
  constexpr double kMaxCoordinateM = 1e8;
  if (!raw.empty() && std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()) > kMaxCoordinateM)
    fail(path, "points reach (" + std::to_string(lo.x()) + ", " + std::to_string(lo.y()) + ", " + std::to_string(lo.z()) +
                   ") to (" + std::to_string(hi.x()) + ", " + std::to_string(hi.y()) + ", " + std::to_string(hi.z()) +
                   "), beyond +-1e8 m: the scale factors or offsets of the header are wrong");
  const std::array<Vec3d, 2> bounds = {lo, hi};
  cloud.origin = raw.empty() ? Vec3d::Zero() : automatic_origin_for(bounds);
  cloud.positions.reserve(raw.size());
  for (const auto& p : raw) cloud.positions.push_back((exact(p) - cloud.origin).cast<float>());
  raw = {};
  if (!rgb.empty()) {
    // The specification stores 16-bit colour; some writers put 8-bit values in it.
    std::uint16_t max_channel = 0;
    for (const auto& c : rgb) max_channel = std::max({max_channel, c[0], c[1], c[2]});
    const int shift = max_channel > 255 ? 8 : 0;
    cloud.colors.reserve(rgb.size());
    for (const auto& c : rgb)
      cloud.colors.emplace_back(static_cast<std::uint8_t>(c[0] >> shift), static_cast<std::uint8_t>(c[1] >> shift),
                                static_cast<std::uint8_t>(c[2] >> shift));
  }
  cloud.crs = crs.crs();
  return cloud;
}

}  // namespace reconplan
