#include "reconplan/io/mesh_format_support.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "reconplan/util/error.h"

namespace reconplan::mesh_formats {
namespace {

// Coordinates beyond this are no place on Earth in any projected or local frame (UTM northings
// stay below 1e7 m): such a vertex is a corrupt value or an outlier, and one of them would turn
// every bounding box, grid and airspace built from the file into nonsense.
constexpr double kMaxCoordinateM = 1e8;

}  // namespace

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

[[noreturn]] void fail(const std::filesystem::path& path, std::size_t line, const std::string& message) {
  const std::string where = path.string() + (line > 0 ? ":" + std::to_string(line) : "");
  throw InputError(where + ": " + message);
}

std::string read_file(const std::filesystem::path& path) {
  // A directory opens as a stream on Linux and then fails deep inside the stream buffer.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, 0, "is a directory, not a file (name the file itself)");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, 0, "cannot open file for reading (" + std::string(std::strerror(errno)) + ")");
  std::string data;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) fail(path, 0, "cannot determine the file size");
  data.resize(static_cast<std::size_t>(size));
  in.seekg(0, std::ios::beg);
  in.read(data.data(), size);
  if (!in) fail(path, 0, "read error");
  return data;
}

void write_file(const std::filesystem::path& path, const std::string& data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw Error(path.string() + ": cannot open file for writing (" + std::strerror(errno) +
                "); check that the directory exists and is writable");
  }
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) throw Error(path.string() + ": write failed (disk full?)");
}

std::string quoted(std::string_view token) {
  // Appended rather than "'" + std::string(token) + "'": GCC 12 warns (-Wrestrict, a false
  // positive) on that concatenation when it cannot see the token's length.
  std::string text;
  text.reserve(token.size() + 2);
  text += '\'';
  text += token;
  text += '\'';
  return text;
}

std::string vertex_problem(double x, double y, double z) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return "has a non-finite coordinate";
  if (std::max({std::abs(x), std::abs(y), std::abs(z)}) > kMaxCoordinateM) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "has a coordinate beyond +-1e8 m (%g, %g, %g): a corrupt value or outlier; "
                  "remove it or fix the file's units",
                  x, y, z);
    return text;
  }
  return {};
}

Color color_from_unit(double r, double g, double b) {
  // NaN is black: clamping keeps a NaN, and rounding one gives no defined integer.
  const auto channel = [](double v) {
    return static_cast<std::uint8_t>(std::isnan(v) ? 0 : std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  return {channel(r), channel(g), channel(b)};
}

}  // namespace reconplan::mesh_formats
