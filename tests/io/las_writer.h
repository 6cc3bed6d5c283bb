#pragma once
// LAS files built byte by byte from the ASPRS specification (LAS 1.2 R15 and 1.4 R15 tables),
// independently of reconplan's reader, for the tests that read them.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace reconplan::test {

/// Little-endian byte buffer with fixed-position writes.
struct Bytes {
  std::string data;
  template <class T>
  void put(std::size_t at, T value) {
    static_assert(std::endian::native == std::endian::little, "the test writes host-order bytes");
    if (data.size() < at + sizeof(T)) data.resize(at + sizeof(T), '\0');
    std::memcpy(data.data() + at, &value, sizeof(T));
  }
  void put_text(std::size_t at, const std::string& text, std::size_t width) {
    if (data.size() < at + width) data.resize(at + width, '\0');
    std::memcpy(data.data() + at, text.data(), std::min(width, text.size()));
  }
};

struct LasPoint {
  double x, y, z;
  int classification;
  std::uint16_t r = 0, g = 0, b = 0;
  bool withheld = false;  // the flag that marks a point deleted
};

struct LasSpec {
  int minor = 2;          // 1.2 or 1.4
  int format = 1;         // point data record format
  double scale = 0.001;
  double offset_x = 500000, offset_y = 5000000, offset_z = 0;
  std::string wkt;        // an OGC WKT VLR (2112) when not empty
  std::vector<std::uint16_t> geokeys;  // a GeoKeyDirectory VLR (34735) when not empty
  std::uint64_t announced_extra = 0;   // points announced beyond those written (truncation)
};

inline std::string make_las(const LasSpec& spec, const std::vector<LasPoint>& points) {
  const std::size_t header_size = spec.minor >= 4 ? 375 : 227;
  const std::size_t record_length = spec.format == 1 ? 28 : spec.format == 2 ? 26 : spec.format == 6 ? 30 : 36;
  Bytes vlrs;
  std::size_t at = 0;
  std::uint32_t num_vlrs = 0;
  auto add_vlr = [&](std::uint16_t id, const std::string& payload) {
    vlrs.put_text(at + 2, "LASF_Projection", 16);
    vlrs.put<std::uint16_t>(at + 18, id);
    vlrs.put<std::uint16_t>(at + 20, static_cast<std::uint16_t>(payload.size()));
    vlrs.put_text(at + 54, payload, payload.size());
    at += 54 + payload.size();
    ++num_vlrs;
  };
  if (!spec.wkt.empty()) add_vlr(2112, spec.wkt + std::string(1, '\0'));
  if (!spec.geokeys.empty()) {
    std::string payload(spec.geokeys.size() * 2, '\0');
    std::memcpy(payload.data(), spec.geokeys.data(), payload.size());
    add_vlr(34735, payload);
  }
  Bytes h;
  h.put_text(0, "LASF", 4);
  h.put<std::uint8_t>(24, 1);
  h.put<std::uint8_t>(25, static_cast<std::uint8_t>(spec.minor));
  h.put_text(26, "reconplan test", 32);
  h.put<std::uint16_t>(94, static_cast<std::uint16_t>(header_size));
  h.put<std::uint32_t>(96, static_cast<std::uint32_t>(header_size + vlrs.data.size()));
  h.put<std::uint32_t>(100, num_vlrs);
  h.put<std::uint8_t>(104, static_cast<std::uint8_t>(spec.format));
  h.put<std::uint16_t>(105, static_cast<std::uint16_t>(record_length));
  const std::uint64_t count = points.size() + spec.announced_extra;
  h.put<std::uint32_t>(107, spec.minor >= 4 ? 0u : static_cast<std::uint32_t>(count));
  for (int k = 0; k < 3; ++k) h.put<double>(131 + 8 * k, spec.scale);
  h.put<double>(155, spec.offset_x);
  h.put<double>(163, spec.offset_y);
  h.put<double>(171, spec.offset_z);
  if (spec.minor >= 4) h.put<std::uint64_t>(247, count);
  h.data.resize(header_size, '\0');
  std::string file = h.data + vlrs.data;
  for (const LasPoint& p : points) {
    Bytes r;
    r.put<std::int32_t>(0, static_cast<std::int32_t>(std::llround((p.x - spec.offset_x) / spec.scale)));
    r.put<std::int32_t>(4, static_cast<std::int32_t>(std::llround((p.y - spec.offset_y) / spec.scale)));
    r.put<std::int32_t>(8, static_cast<std::int32_t>(std::llround((p.z - spec.offset_z) / spec.scale)));
    if (spec.format <= 5) {  // 5 bits of class, then the synthetic, key-point and withheld bits
      r.put<std::uint8_t>(15, static_cast<std::uint8_t>(p.classification | (p.withheld ? 0x80 : 0)));
    } else {  // a class byte of its own; flags: synthetic, key-point, withheld, overlap
      r.put<std::uint8_t>(15, static_cast<std::uint8_t>(p.withheld ? 0x04 : 0));
      r.put<std::uint8_t>(16, static_cast<std::uint8_t>(p.classification));
    }
    const std::size_t rgb = spec.format == 2 ? 20 : spec.format == 7 ? 30 : 0;
    if (rgb) {
      r.put<std::uint16_t>(rgb, p.r);
      r.put<std::uint16_t>(rgb + 2, p.g);
      r.put<std::uint16_t>(rgb + 4, p.b);
    }
    r.data.resize(record_length, '\0');
    file += r.data;
  }
  return file;
}

}  // namespace reconplan::test
