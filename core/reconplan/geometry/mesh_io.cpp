// Mesh and point-set files: OBJ, PLY (ascii, binary little/big endian) and OFF.
//
// Readers load the whole file into memory and parse it in one pass. Every problem becomes one
// InputError "path:line: what is wrong" (binary PLY data has no lines: "path: ... element N").
// Writers format into memory and write once, so a failed write never leaves half a header behind
// unnoticed.
#include "reconplan/geometry/mesh_io.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <string_view>

#include "reconplan/geometry/local_frame.h"
#include "reconplan/util/error.h"
#include "reconplan/util/file_format.h"

namespace reconplan {
namespace {

using Color = Eigen::Matrix<std::uint8_t, 3, 1>;

/// A mesh as the file gives it: vertex positions in double (the file's own coordinates, which
/// may be a projected CRS far from zero), everything else as in TriangleMesh (whose `vertices`
/// stay empty until to_mesh() shifts and rounds them; see local_frame.h).
struct FileMesh {
  std::vector<Vec3d> positions;
  TriangleMesh mesh;

  TriangleMesh to_mesh(const Vec3d& origin) && {
    mesh.vertices = to_local_float(positions, origin);
    return std::move(mesh);
  }
};

// ---------------------------------------------------------------------------------------------
// Shared helpers

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

[[noreturn]] void fail(const std::filesystem::path& path, std::size_t line,
                       const std::string& message) {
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

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

/// Splits one line into whitespace-separated tokens.
void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

/// Calls f(line_number, line) for each line of text (without the newline).
template <class F>
void for_each_line(std::string_view text, F&& f) {
  std::size_t number = 0, start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    f(++number, text.substr(start, end - start));
    start = end + 1;
  }
}

std::string_view strip_comment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

template <class T>
bool parse_number(std::string_view token, T& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);  // from_chars rejects '+'
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

std::string quoted(std::string_view token) { return "'" + std::string(token) + "'"; }

// Coordinates beyond this are no place on Earth in any projected or local frame (UTM northings
// stay below 1e7 m): such a vertex is a corrupt value or an outlier, and one of them would turn
// every bounding box, grid and airspace built from the file into nonsense.
constexpr double kMaxCoordinateM = 1e8;

/// Empty if the vertex is usable, else what is wrong with it.
std::string vertex_problem(double x, double y, double z) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return "has a non-finite coordinate";
  if (std::max({std::abs(x), std::abs(y), std::abs(z)}) > kMaxCoordinateM) {
    char text[160];
    std::snprintf(text, sizeof text, "has a coordinate beyond +-1e8 m (%g, %g, %g): a corrupt value or outlier; "
                  "remove it or fix the file's units", x, y, z);
    return text;
  }
  return {};
}

Color color_from_unit(double r, double g, double b) {
  const auto channel = [](double v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  return {channel(r), channel(g), channel(b)};
}

template <class T>
void append_number(std::string& out, T value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);  // shortest round trip
  out.append(buffer, result.ptr);
}

/// Resolves a 1-based (or negative, relative) OBJ/OFF-style index, reporting problems at `line`.
int resolve_obj_index(const std::filesystem::path& path, std::size_t line, std::string_view token,
                      std::size_t vertex_count) {
  const std::string_view number = token.substr(0, token.find('/'));
  long long index = 0;
  if (!parse_number(number, index)) {
    fail(path, line, "face vertex " + quoted(token) + " is not a vertex index");
  }
  if (index == 0) fail(path, line, "face vertex index 0 is invalid (OBJ indices start at 1)");
  const long long resolved = index > 0 ? index - 1 : static_cast<long long>(vertex_count) + index;
  if (resolved < 0 || resolved >= static_cast<long long>(vertex_count)) {
    fail(path, line,
         "face vertex index " + std::to_string(index) + " refers to a vertex that is not defined (" +
             std::to_string(vertex_count) + " vertices defined so far)");
  }
  return static_cast<int>(resolved);
}

void require_faces(const std::filesystem::path& path, const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) {
    fail(path, 0, "contains no faces; a mesh is needed here (a point cloud cannot be used)");
  }
}

// ---------------------------------------------------------------------------------------------
// OBJ

FileMesh read_obj(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  FileMesh file;
  TriangleMesh& mesh = file.mesh;
  std::vector<Color> colors;
  std::vector<std::string_view> tokens;
  std::vector<int> polygon;
  for_each_line(text, [&](std::size_t line, std::string_view raw) {
    split_tokens(strip_comment(raw), tokens);
    if (tokens.empty()) return;
    if (tokens[0] == "v") {
      // "v x y z [w]" or the common colour extension "v x y z r g b" (colours in [0, 1]).
      if (tokens.size() < 4) fail(path, line, "vertex needs 3 coordinates ('v x y z')");
      double values[6] = {};
      const std::size_t n = std::min<std::size_t>(tokens.size() - 1, 6);
      for (std::size_t k = 0; k < n; ++k) {
        if (!parse_number(tokens[k + 1], values[k])) {
          fail(path, line, "vertex coordinate " + quoted(tokens[k + 1]) + " is not a number");
        }
      }
      if (std::string problem = vertex_problem(values[0], values[1], values[2]); !problem.empty()) {
        fail(path, line, "vertex " + problem);
      }
      file.positions.emplace_back(values[0], values[1], values[2]);
      if (tokens.size() == 7) colors.push_back(color_from_unit(values[3], values[4], values[5]));
    } else if (tokens[0] == "f") {
      if (tokens.size() < 4) fail(path, line, "face needs at least 3 vertices");
      polygon.clear();
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        polygon.push_back(resolve_obj_index(path, line, tokens[k], file.positions.size()));
      }
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {  // fan triangulation
        mesh.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
      }
    }
    // vt, vn, o, g, s, usemtl, mtllib, l, p ... carry nothing reconplan uses.
  });
  // Colours only count if every vertex has one; a partial set cannot be attributed.
  if (!colors.empty() && colors.size() == file.positions.size()) mesh.vertex_colors = std::move(colors);
  return file;
}

void write_obj(const std::filesystem::path& path, const TriangleMesh& mesh) {
  std::string out = "# reconplan mesh: " + std::to_string(mesh.num_vertices()) + " vertices, " +
                    std::to_string(mesh.num_triangles()) + " triangles (ENU metres)\n";
  const bool colored = !mesh.vertex_colors.empty();
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    out += "v";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_number(out, mesh.vertices[i][k]);
    }
    if (colored) {
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_number(out, static_cast<float>(mesh.vertex_colors[i][k]) / 255.0f);
      }
    }
    out += '\n';
  }
  for (const Vec3i& t : mesh.triangles) {
    out += "f";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_number(out, t[k] + 1);
    }
    out += '\n';
  }
  write_file(path, out);
}

// ---------------------------------------------------------------------------------------------
// OFF (and COFF with per-vertex colours)

FileMesh read_off(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  struct Line {
    std::size_t number;
    std::vector<std::string_view> tokens;
  };
  std::vector<Line> lines;
  for_each_line(text, [&](std::size_t number, std::string_view raw) {
    Line line{number, {}};
    split_tokens(strip_comment(raw), line.tokens);
    if (!line.tokens.empty()) lines.push_back(std::move(line));
  });
  if (lines.empty() || (lines[0].tokens[0] != "OFF" && lines[0].tokens[0] != "COFF")) {
    fail(path, lines.empty() ? 1 : lines[0].number, "not an OFF file (first line must be 'OFF')");
  }
  const bool colored = lines[0].tokens[0] == "COFF";
  // The counts may follow the keyword on the same line.
  std::vector<std::string_view> counts(lines[0].tokens.begin() + 1, lines[0].tokens.end());
  std::size_t next = 1, counts_line = lines[0].number;
  if (counts.empty()) {
    if (lines.size() < 2) fail(path, lines[0].number, "missing vertex and face counts");
    counts = lines[1].tokens;
    counts_line = lines[1].number;
    next = 2;
  }
  long long num_vertices = 0, num_faces = 0;
  if (counts.size() < 2 || !parse_number(counts[0], num_vertices) ||
      !parse_number(counts[1], num_faces) || num_vertices < 0 || num_faces < 0) {
    fail(path, counts_line, "expected 'vertices faces edges' counts");
  }
  // Compared one by one first: the sum of two huge counts would overflow.
  const auto lines_left = static_cast<long long>(lines.size() - next);
  if (num_vertices > lines_left || num_faces > lines_left || num_vertices + num_faces > lines_left) {
    fail(path, lines.back().number,
         "file ends early: the header announces " + std::to_string(num_vertices) +
             " vertices and " + std::to_string(num_faces) + " faces");
  }
  FileMesh file;
  TriangleMesh& mesh = file.mesh;
  file.positions.reserve(static_cast<std::size_t>(num_vertices));
  for (long long i = 0; i < num_vertices; ++i) {
    const Line& line = lines[next++];
    const std::size_t needed = colored ? 6 : 3;
    if (line.tokens.size() < needed) {
      fail(path, line.number, "vertex needs " + std::to_string(needed) + " values");
    }
    double v[6] = {};
    for (std::size_t k = 0; k < needed; ++k) {
      if (!parse_number(line.tokens[k], v[k])) {
        fail(path, line.number, "vertex value " + quoted(line.tokens[k]) + " is not a number");
      }
    }
    if (std::string problem = vertex_problem(v[0], v[1], v[2]); !problem.empty()) {
      fail(path, line.number, "vertex " + problem);
    }
    file.positions.emplace_back(v[0], v[1], v[2]);
    if (colored) {
      // COFF colours are integers 0..255 or floats 0..1.
      const bool unit = line.tokens[3].find('.') != std::string_view::npos;
      mesh.vertex_colors.push_back(
          unit ? color_from_unit(v[3], v[4], v[5])
               : Color(static_cast<std::uint8_t>(std::clamp(v[3], 0.0, 255.0)),
                       static_cast<std::uint8_t>(std::clamp(v[4], 0.0, 255.0)),
                       static_cast<std::uint8_t>(std::clamp(v[5], 0.0, 255.0))));
    }
  }
  std::vector<int> polygon;
  for (long long i = 0; i < num_faces; ++i) {
    const Line& line = lines[next++];
    long long n = 0;
    if (!parse_number(line.tokens[0], n) || n < 3) {
      fail(path, line.number, "face must start with its vertex count (at least 3)");
    }
    if (line.tokens.size() < static_cast<std::size_t>(n) + 1) {
      fail(path, line.number, "face announces " + std::to_string(n) + " vertices but lists fewer");
    }
    polygon.clear();
    for (long long k = 1; k <= n; ++k) {
      long long index = 0;
      if (!parse_number(line.tokens[k], index)) {
        fail(path, line.number, "face vertex " + quoted(line.tokens[k]) + " is not an index");
      }
      if (index < 0 || index >= num_vertices) {
        fail(path, line.number,
             "face vertex index " + std::to_string(index) + " out of range (the file has " +
                 std::to_string(num_vertices) + " vertices, valid 0.." +
                 std::to_string(num_vertices - 1) + ")");
      }
      polygon.push_back(static_cast<int>(index));
    }
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
      mesh.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
    }
  }
  // Lines left over mean the header's counts are wrong: vertices would have been read as faces
  // or the other way round, and the mesh would be silently different from the file.
  if (next < lines.size()) {
    fail(path, lines[next].number,
         "more data than the header announces (" + std::to_string(num_vertices) + " vertices and " +
             std::to_string(num_faces) + " faces); fix the counts on line " + std::to_string(counts_line));
  }
  return file;
}

void write_off(const std::filesystem::path& path, const TriangleMesh& mesh) {
  const bool colored = !mesh.vertex_colors.empty();
  std::string out = colored ? "COFF\n" : "OFF\n";
  out += std::to_string(mesh.num_vertices()) + " " + std::to_string(mesh.num_triangles()) + " 0\n";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (k > 0) out += ' ';
      append_number(out, mesh.vertices[i][k]);
    }
    if (colored) {
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_number(out, static_cast<int>(mesh.vertex_colors[i][k]));
      }
      out += " 255";
    }
    out += '\n';
  }
  for (const Vec3i& t : mesh.triangles) {
    out += '3';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_number(out, t[k]);
    }
    out += '\n';
  }
  write_file(path, out);
}

// ---------------------------------------------------------------------------------------------
// PLY

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

std::optional<PlyType> parse_ply_type(std::string_view name) {
  if (name == "char" || name == "int8") return PlyType::Int8;
  if (name == "uchar" || name == "uint8") return PlyType::UInt8;
  if (name == "short" || name == "int16") return PlyType::Int16;
  if (name == "ushort" || name == "uint16") return PlyType::UInt16;
  if (name == "int" || name == "int32") return PlyType::Int32;
  if (name == "uint" || name == "uint32") return PlyType::UInt32;
  if (name == "float" || name == "float32") return PlyType::Float32;
  if (name == "double" || name == "float64") return PlyType::Float64;
  return std::nullopt;
}

std::size_t ply_type_size(PlyType type) {
  switch (type) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

bool ply_type_is_float(PlyType type) { return type == PlyType::Float32 || type == PlyType::Float64; }

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;  // of the values
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;

  /// Index of the first property with one of the names, or -1.
  int find(std::initializer_list<std::string_view> names) const {
    for (std::size_t i = 0; i < properties.size(); ++i) {
      for (std::string_view n : names) {
        if (properties[i].name == n) return static_cast<int>(i);
      }
    }
    return -1;
  }
  /// Smallest number of bytes one entry takes in a binary file (lists at least their count).
  std::size_t min_binary_size() const {
    std::size_t size = 0;
    for (const PlyProperty& p : properties) size += ply_type_size(p.is_list ? p.count_type : p.type);
    return size;
  }
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;   // first byte after "end_header\n"
  std::size_t header_lines = 0;  // lines up to and including end_header
};

PlyHeader parse_ply_header(const std::filesystem::path& path, const std::string& data) {
  PlyHeader header;
  std::size_t pos = 0, line_number = 0;
  std::vector<std::string_view> tokens;
  bool has_format = false;
  while (true) {
    if (pos >= data.size()) fail(path, line_number, "PLY header has no 'end_header' line");
    std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    const std::string_view line(data.data() + pos, end - pos);
    pos = std::min(end + 1, data.size());
    ++line_number;
    split_tokens(line, tokens);
    if (line_number == 1) {
      if (tokens.size() != 1 || tokens[0] != "ply") {
        fail(path, 1, "not a PLY file (the first line must be 'ply')");
      }
      continue;
    }
    if (tokens.empty() || tokens[0] == "comment" || tokens[0] == "obj_info") continue;
    if (tokens[0] == "end_header") break;
    if (tokens[0] == "format") {
      if (tokens.size() < 2) fail(path, line_number, "format line lacks the encoding");
      if (tokens[1] == "ascii") {
        header.format = PlyFormat::Ascii;
      } else if (tokens[1] == "binary_little_endian") {
        header.format = PlyFormat::BinaryLittleEndian;
      } else if (tokens[1] == "binary_big_endian") {
        header.format = PlyFormat::BinaryBigEndian;
      } else {
        fail(path, line_number,
             "unsupported PLY format " + quoted(tokens[1]) +
                 " (use ascii, binary_little_endian or binary_big_endian)");
      }
      has_format = true;
    } else if (tokens[0] == "element") {
      PlyElement element;
      long long count = -1;
      if (tokens.size() != 3 || !parse_number(tokens[2], count) || count < 0) {
        fail(path, line_number, "expected 'element NAME COUNT'");
      }
      element.name = std::string(tokens[1]);
      element.count = static_cast<std::uint64_t>(count);
      header.elements.push_back(std::move(element));
    } else if (tokens[0] == "property") {
      if (header.elements.empty()) fail(path, line_number, "property before any element");
      PlyProperty property;
      if (tokens.size() == 5 && tokens[1] == "list") {
        const auto count_type = parse_ply_type(tokens[2]);
        const auto value_type = parse_ply_type(tokens[3]);
        if (!count_type || !value_type) fail(path, line_number, "unknown PLY type in list property");
        if (ply_type_is_float(*count_type)) fail(path, line_number, "list count type must be an integer type");
        property.is_list = true;
        property.count_type = *count_type;
        property.type = *value_type;
        property.name = std::string(tokens[4]);
      } else if (tokens.size() == 3) {
        const auto type = parse_ply_type(tokens[1]);
        if (!type) fail(path, line_number, "unknown PLY type " + quoted(tokens[1]));
        property.type = *type;
        property.name = std::string(tokens[2]);
      } else {
        fail(path, line_number, "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      header.elements.back().properties.push_back(std::move(property));
    } else {
      fail(path, line_number, "unknown PLY header keyword " + quoted(tokens[0]));
    }
  }
  if (!has_format) fail(path, line_number, "PLY header has no 'format' line");
  header.data_offset = pos;
  header.header_lines = line_number;
  return header;
}

/// Reads values from the ASCII body: whitespace-separated tokens, tracking the line.
class AsciiPlySource {
 public:
  AsciiPlySource(const std::string& data, std::size_t offset, std::size_t first_line)
      : data_(data), pos_(offset), line_(first_line) {}
  /// Returns an empty string on success, the problem otherwise.
  std::string next(PlyType type, double& value) {
    while (pos_ < data_.size() && is_space(data_[pos_])) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= data_.size()) return "unexpected end of file";
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !is_space(data_[pos_])) ++pos_;
    const std::string_view token(data_.data() + start, pos_ - start);
    if (!parse_number(token, value)) return quoted(token) + " is not a number";
    if (!ply_type_is_float(type) && value != std::floor(value)) {
      return quoted(token) + " is not an integer";
    }
    return {};
  }
  std::size_t line() const { return line_; }
  std::size_t bytes_left() const { return data_.size() - pos_; }

 private:
  const std::string& data_;
  std::size_t pos_;
  std::size_t line_;
};

/// Reads values from a binary body in the file's byte order.
class BinaryPlySource {
 public:
  BinaryPlySource(const std::string& data, std::size_t offset, bool big_endian)
      : data_(data), pos_(offset), swap_(big_endian != (std::endian::native == std::endian::big)) {}
  std::string next(PlyType type, double& value) {
    const std::size_t size = ply_type_size(type);
    if (data_.size() - pos_ < size) return "truncated binary data (the file ends early)";
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + pos_, size);
    pos_ += size;
    if (swap_) std::reverse(bytes, bytes + size);
    value = decode(type, bytes);
    return {};
  }
  std::size_t line() const { return 0; }
  std::size_t bytes_left() const { return data_.size() - pos_; }

 private:
  template <class T>
  static double as(const unsigned char* bytes) {
    T v;
    std::memcpy(&v, bytes, sizeof v);
    return static_cast<double>(v);
  }
  static double decode(PlyType type, const unsigned char* b) {
    switch (type) {
      case PlyType::Int8: return as<std::int8_t>(b);
      case PlyType::UInt8: return as<std::uint8_t>(b);
      case PlyType::Int16: return as<std::int16_t>(b);
      case PlyType::UInt16: return as<std::uint16_t>(b);
      case PlyType::Int32: return as<std::int32_t>(b);
      case PlyType::UInt32: return as<std::uint32_t>(b);
      case PlyType::Float32: return as<float>(b);
      case PlyType::Float64: return as<double>(b);
    }
    return 0.0;
  }
  const std::string& data_;
  std::size_t pos_;
  bool swap_;
};

/// One entry of an element: its scalar values and list values, by property index.
struct PlyRow {
  std::vector<double> scalars;
  std::vector<std::vector<double>> lists;
};

/// Reads every element in order, calling on_row(element, entry, row, line) for each entry.
template <class Source, class OnRow>
void read_ply_body(const std::filesystem::path& path, const PlyHeader& header, Source& source,
                   OnRow&& on_row) {
  for (const PlyElement& element : header.elements) {
    // An element without properties has no data; looping over its (possibly huge) count would
    // only spin.
    if (element.properties.empty()) continue;
    const std::size_t min_size = header.format == PlyFormat::Ascii ? 2 : element.min_binary_size();
    if (element.count > 0 && min_size > 0 && element.count > source.bytes_left() / min_size) {
      fail(path, source.line(),
           "element '" + element.name + "' announces " + std::to_string(element.count) +
               " entries but the file is too short for them (truncated file?)");
    }
    PlyRow row;
    row.scalars.assign(element.properties.size(), 0.0);
    row.lists.resize(element.properties.size());
    for (std::uint64_t entry = 0; entry < element.count; ++entry) {
      std::size_t entry_line = 0;
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        const auto problem = [&](const std::string& what) {
          fail(path, source.line(),
               what + " in element '" + element.name + "' entry " + std::to_string(entry) +
                   " of " + std::to_string(element.count) + ", property '" + property.name + "'");
        };
        double value = 0.0;
        if (std::string error = source.next(property.is_list ? property.count_type : property.type, value);
            !error.empty()) {
          problem(error);
        }
        if (p == 0) entry_line = source.line();
        if (!property.is_list) {
          row.scalars[p] = value;
          continue;
        }
        if (value < 0 || value > 1e6) problem("invalid list length " + std::to_string(value));
        const auto length = static_cast<std::size_t>(value);
        std::vector<double>& list = row.lists[p];
        list.resize(length);
        for (std::size_t k = 0; k < length; ++k) {
          if (std::string error = source.next(property.type, list[k]); !error.empty()) problem(error);
        }
      }
      on_row(element, entry, row, entry_line);
    }
  }
}

/// What a vertex element's properties mean to reconplan.
struct VertexLayout {
  int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1, red = -1, green = -1, blue = -1, value = -1;
  bool float_colors = false;

  explicit VertexLayout(const PlyElement& e) {
    x = e.find({"x"});
    y = e.find({"y"});
    z = e.find({"z"});
    nx = e.find({"nx"});
    ny = e.find({"ny"});
    nz = e.find({"nz"});
    red = e.find({"red", "r", "diffuse_red"});
    green = e.find({"green", "g", "diffuse_green"});
    blue = e.find({"blue", "b", "diffuse_blue"});
    if (nx < 0 || ny < 0 || nz < 0) nx = ny = nz = -1;
    if (red < 0 || green < 0 || blue < 0) red = green = blue = -1;
    float_colors = red >= 0 && ply_type_is_float(e.properties[red].type);
    // The value is the first remaining scalar property (e.g. "quality", "reconstructability").
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const int k = static_cast<int>(i);
      const bool known = k == x || k == y || k == z || k == nx || k == ny || k == nz || k == red ||
                         k == green || k == blue || e.properties[i].name == "alpha" ||
                         e.properties[i].name == "a" || e.properties[i].name == "diffuse_alpha";
      if (!known && !e.properties[i].is_list) {
        value = k;
        break;
      }
    }
  }
  Color color(const PlyRow& row) const {
    if (float_colors) return color_from_unit(row.scalars[red], row.scalars[green], row.scalars[blue]);
    const auto channel = [&](int p) {
      return static_cast<std::uint8_t>(std::clamp(row.scalars[p], 0.0, 255.0));
    };
    return {channel(red), channel(green), channel(blue)};
  }
};

struct PlyData {
  FileMesh file;
  std::vector<Vec3f> normals;
  std::vector<float> values;
  std::string value_name;
};

PlyData read_ply(const std::filesystem::path& path) {
  const std::string data = read_file(path);
  const PlyHeader header = parse_ply_header(path, data);
  const auto vertex_it = std::find_if(header.elements.begin(), header.elements.end(),
                                      [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex_it == header.elements.end()) fail(path, 0, "PLY file has no 'vertex' element");
  const VertexLayout layout(*vertex_it);
  if (layout.x < 0 || layout.y < 0 || layout.z < 0) {
    fail(path, 0, "the 'vertex' element lacks one of the properties x, y, z");
  }
  for (const PlyProperty& p : vertex_it->properties) {
    if (p.is_list && (p.name == "x" || p.name == "y" || p.name == "z")) {
      fail(path, 0, "vertex property '" + p.name + "' must be a scalar, not a list");
    }
  }
  const auto face_it = std::find_if(header.elements.begin(), header.elements.end(),
                                    [](const PlyElement& e) { return e.name == "face"; });
  int face_list = -1;
  if (face_it != header.elements.end()) {
    face_list = face_it->find({"vertex_indices", "vertex_index"});
    if (face_list < 0 || !face_it->properties[face_list].is_list) {
      fail(path, 0, "the 'face' element lacks the list property vertex_indices");
    }
    if (ply_type_is_float(face_it->properties[face_list].type)) {
      fail(path, 0, "face vertex indices must have an integer type");
    }
  }

  const PlyElement* vertex_element = &*vertex_it;
  const PlyElement* face_element = face_it == header.elements.end() ? nullptr : &*face_it;
  PlyData out;
  const std::size_t num_vertices = vertex_it->count;
  if (num_vertices > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    fail(path, 0, "the 'vertex' element announces " + std::to_string(num_vertices) +
                      " vertices, more than reconplan can index (2^31 - 1); split the file");
  }
  if (layout.value >= 0) out.value_name = vertex_it->properties[layout.value].name;
  std::vector<int> polygon;
  const auto on_row = [&](const PlyElement& element, std::uint64_t entry, const PlyRow& row,
                          std::size_t line) {
    if (&element == vertex_element) {
      if (std::string problem = vertex_problem(row.scalars[layout.x], row.scalars[layout.y], row.scalars[layout.z]);
          !problem.empty()) {
        fail(path, line, "vertex " + std::to_string(entry) + " " + problem);
      }
      out.file.positions.emplace_back(row.scalars[layout.x], row.scalars[layout.y], row.scalars[layout.z]);
      if (layout.nx >= 0) {
        out.normals.emplace_back(static_cast<float>(row.scalars[layout.nx]),
                                 static_cast<float>(row.scalars[layout.ny]),
                                 static_cast<float>(row.scalars[layout.nz]));
      }
      if (layout.red >= 0) out.file.mesh.vertex_colors.push_back(layout.color(row));
      if (layout.value >= 0) out.values.push_back(static_cast<float>(row.scalars[layout.value]));
    } else if (&element == face_element) {
      const std::vector<double>& indices = row.lists[face_list];
      if (indices.size() < 3) {
        fail(path, line, "face " + std::to_string(entry) + " has " + std::to_string(indices.size()) +
                             " vertices (at least 3 needed)");
      }
      polygon.clear();
      for (double index : indices) {
        if (index < 0 || index >= static_cast<double>(num_vertices)) {
          fail(path, line,
               "face " + std::to_string(entry) + " has vertex index " +
                   std::to_string(static_cast<long long>(index)) + " out of range (the file has " +
                   std::to_string(num_vertices) + " vertices)");
        }
        polygon.push_back(static_cast<int>(index));
      }
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
        out.file.mesh.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
      }
    }
  };
  if (header.format == PlyFormat::Ascii) {
    AsciiPlySource source(data, header.data_offset, header.header_lines + 1);
    read_ply_body(path, header, source, on_row);
  } else {
    BinaryPlySource source(data, header.data_offset, header.format == PlyFormat::BinaryBigEndian);
    read_ply_body(path, header, source, on_row);
  }
  return out;
}

/// Writes PLY headers and bodies; binary data is little endian whatever the host.
/// Writes a PLY file as it is made, a few MiB at a time: a city-size sample cloud (60 M points,
/// 2 GB) is never held in memory as a whole.
class PlyWriter {
 public:
  PlyWriter(const std::filesystem::path& path, PlyEncoding encoding)
      : path_(path), ascii_(encoding == PlyEncoding::Ascii), file_(path, std::ios::binary | std::ios::trunc) {
    if (!file_) {
      throw Error(path.string() + ": cannot open file for writing (" + std::strerror(errno) +
                  "); check that the directory exists and is writable");
    }
    out_ = "ply\nformat ";
    out_ += ascii_ ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
    out_ += "comment written by reconplan (ENU metres)\n";
  }
  void header_line(const std::string& line) { out_ += line + "\n"; }
  void end_header() { out_ += "end_header\n"; }
  template <class T>
  void value(T v) {
    if (ascii_) {
      if (!at_line_start_) out_ += ' ';
      if constexpr (sizeof(T) == 1) {
        append_number(out_, static_cast<int>(v));
      } else {
        append_number(out_, v);
      }
      at_line_start_ = false;
      return;
    }
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
    out_.append(reinterpret_cast<const char*>(bytes), sizeof(T));
  }
  void end_row() {
    if (ascii_) out_ += '\n';
    at_line_start_ = true;
    if (out_.size() >= kFlushBytes) flush();
  }
  /// Writes what is left and closes the file; every write is checked (a full disk is an error).
  void close() {
    flush();
    file_.close();
    if (!file_) throw Error(path_.string() + ": write failed (disk full?)");
  }

 private:
  static constexpr std::size_t kFlushBytes = std::size_t{4} << 20;
  void flush() {
    file_.write(out_.data(), static_cast<std::streamsize>(out_.size()));
    if (!file_) throw Error(path_.string() + ": write failed (disk full?)");
    out_.clear();
  }
  std::filesystem::path path_;
  bool ascii_;
  bool at_line_start_ = true;
  std::ofstream file_;
  std::string out_;
};

void write_ply_mesh(const std::filesystem::path& path, const TriangleMesh& mesh, PlyEncoding encoding) {
  const bool colored = !mesh.vertex_colors.empty();
  PlyWriter w(path, encoding);
  w.header_line("element vertex " + std::to_string(mesh.num_vertices()));
  w.header_line("property float x");
  w.header_line("property float y");
  w.header_line("property float z");
  if (colored) {
    w.header_line("property uchar red");
    w.header_line("property uchar green");
    w.header_line("property uchar blue");
  }
  w.header_line("element face " + std::to_string(mesh.num_triangles()));
  w.header_line("property list uchar int vertex_indices");
  w.end_header();
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) w.value(mesh.vertices[i][k]);
    if (colored) {
      for (int k = 0; k < 3; ++k) w.value(mesh.vertex_colors[i][k]);
    }
    w.end_row();
  }
  for (const Vec3i& t : mesh.triangles) {
    w.value(std::uint8_t{3});
    for (int k = 0; k < 3; ++k) w.value(static_cast<std::int32_t>(t[k]));
    w.end_row();
  }
  w.close();
}

void check_writable_mesh(const std::filesystem::path& path, const TriangleMesh& mesh) {
  if (!mesh.vertex_colors.empty() && mesh.vertex_colors.size() != mesh.vertices.size()) {
    throw Error(path.string() + ": cannot write a mesh with " +
                std::to_string(mesh.vertex_colors.size()) + " colours for " +
                std::to_string(mesh.vertices.size()) + " vertices");
  }
  const auto n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (mesh.triangles[i].minCoeff() < 0 || mesh.triangles[i].maxCoeff() >= n) {
      throw Error(path.string() + ": cannot write triangle " + std::to_string(i) +
                  " with a vertex index out of range");
    }
  }
}

FileMesh read_file_mesh(const std::filesystem::path& path) {
  // By content first (file_format.h): a mesh exported as .txt or .dat is still read.
  switch (const FileFormat format = detect_file_format(path)) {
    case FileFormat::Ply: return std::move(read_ply(path).file);
    case FileFormat::Off: return read_off(path);
    case FileFormat::Obj: return read_obj(path);
    case FileFormat::Unknown: break;
    default:
      fail(path, 0, std::string("is a ") + file_format_name(format) +
                        " file, not a mesh (meshes are OBJ, PLY or OFF files; set the input's source to match)");
  }
  const std::string ext = lower_extension(path);
  if (ext == ".off") return read_off(path);
  if (ext == ".ply") return std::move(read_ply(path).file);
  fail(path, 0, "unknown mesh format '" + ext + "' (use a .obj, .ply or .off file)");
}

TriangleMesh finish_mesh(const std::filesystem::path& path, FileMesh file, const Vec3d& origin) {
  TriangleMesh mesh = std::move(file).to_mesh(origin);
  require_faces(path, mesh);
  validate_mesh(mesh, path.string());
  return mesh;
}

}  // namespace

TriangleMesh read_mesh(const std::filesystem::path& path) {
  return finish_mesh(path, read_file_mesh(path), Vec3d::Zero());
}

TriangleMesh read_mesh(const std::filesystem::path& path, Vec3d& origin) {
  FileMesh file = read_file_mesh(path);
  origin = automatic_origin_for(file.positions);
  return finish_mesh(path, std::move(file), origin);
}

void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh, PlyEncoding encoding) {
  check_writable_mesh(path, mesh);
  const std::string ext = lower_extension(path);
  if (ext == ".obj") {
    write_obj(path, mesh);
  } else if (ext == ".off") {
    write_off(path, mesh);
  } else if (ext == ".ply") {
    write_ply_mesh(path, mesh, encoding);
  } else {
    throw Error(path.string() + ": unknown mesh format '" + ext + "' (use .obj, .ply or .off)");
  }
}

PointCloud read_point_cloud_ply(const std::filesystem::path& path) {
  PlyData data = read_ply(path);  // by content: the header says whether it is a PLY
  PointCloud cloud;
  cloud.origin = automatic_origin_for(data.file.positions);
  cloud.positions = to_local_float(data.file.positions, cloud.origin);
  cloud.normals = std::move(data.normals);
  cloud.colors = std::move(data.file.mesh.vertex_colors);
  cloud.values = std::move(data.values);
  if (!data.value_name.empty()) cloud.value_name = data.value_name;
  return cloud;
}

void write_point_cloud_ply(const std::filesystem::path& path, const PointCloud& cloud, PlyEncoding encoding) {
  PointCloudView view;
  view.origin = cloud.origin;
  view.positions = cloud.positions;
  view.normals = cloud.normals;
  view.colors = cloud.colors;
  view.values = cloud.values;
  view.value_name = cloud.value_name;
  write_point_cloud_ply(path, view, encoding);
}

void write_point_cloud_ply(const std::filesystem::path& path, const PointCloudView& cloud, PlyEncoding encoding) {
  const std::size_t n = cloud.positions.size();
  const auto check_size = [&](std::size_t size, const char* field) {
    if (size != 0 && size != n) {
      throw Error(path.string() + ": point cloud has " + std::to_string(size) + " " + field +
                  " for " + std::to_string(n) + " points (need none or one per point)");
    }
  };
  check_size(cloud.normals.size(), "normals");
  check_size(cloud.colors.size(), "colours");
  check_size(cloud.values.size(), "values");
  const bool valid_name = !cloud.value_name.empty() &&
                          std::none_of(cloud.value_name.begin(), cloud.value_name.end(), is_space);
  if (!cloud.values.empty() && !valid_name) {
    throw Error(path.string() + ": point value name '" + cloud.value_name +
                "' is not a valid PLY property name (non-empty, no spaces)");
  }
  // A shifted cloud is written in its file coordinates, which need double precision.
  const bool shifted = cloud.origin != Vec3d::Zero();
  PlyWriter w(path, encoding);
  w.header_line("element vertex " + std::to_string(n));
  for (const char* axis : {"x", "y", "z"})
    w.header_line(std::string(shifted ? "property double " : "property float ") + axis);
  if (!cloud.normals.empty()) {
    for (const char* axis : {"nx", "ny", "nz"}) w.header_line(std::string("property float ") + axis);
  }
  if (!cloud.colors.empty()) {
    for (const char* c : {"red", "green", "blue"}) w.header_line(std::string("property uchar ") + c);
  }
  if (!cloud.values.empty()) w.header_line("property float " + cloud.value_name);
  w.end_header();
  for (std::size_t i = 0; i < n; ++i) {
    if (shifted) {
      const Vec3d p = cloud.positions[i].cast<double>() + cloud.origin;
      for (int k = 0; k < 3; ++k) w.value(p[k]);
    } else {
      for (int k = 0; k < 3; ++k) w.value(cloud.positions[i][k]);
    }
    if (!cloud.normals.empty()) {
      for (int k = 0; k < 3; ++k) w.value(cloud.normals[i][k]);
    }
    if (!cloud.colors.empty()) {
      for (int k = 0; k < 3; ++k) w.value(cloud.colors[i][k]);
    }
    if (!cloud.values.empty()) w.value(cloud.values[i]);
    w.end_row();
  }
  w.close();
}

}  // namespace reconplan
