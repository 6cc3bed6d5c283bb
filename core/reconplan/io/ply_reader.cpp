#include "reconplan/io/ply_format.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>

namespace reconplan {
namespace mesh_formats {
namespace {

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

/// The values an integer PLY type holds (a binary file cannot exceed them; an ascii one can).
std::pair<double, double> ply_integer_range(PlyType type) {
  switch (type) {
    case PlyType::Int8: return {-128.0, 127.0};
    case PlyType::UInt8: return {0.0, 255.0};
    case PlyType::Int16: return {-32768.0, 32767.0};
    case PlyType::UInt16: return {0.0, 65535.0};
    case PlyType::Int32: return {-2147483648.0, 2147483647.0};
    default: return {0.0, 4294967295.0};  // UInt32
  }
}

const char* ply_type_name(PlyType type) {
  static const char* const names[] = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double"};
  return names[static_cast<int>(type)];
}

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
             "unsupported PLY format " + quoted(tokens[1]) + " (use ascii, binary_little_endian or binary_big_endian)");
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
    if (!ply_type_is_float(type)) {
      if (value != std::floor(value)) return quoted(token) + " is not an integer";
      // In range, so that every later conversion to an integer is defined (an ascii file can say
      // 1e88 or inf where a binary one cannot).
      const auto [lowest, highest] = ply_integer_range(type);
      if (!(value >= lowest && value <= highest)) {
        return quoted(token) + " is outside the range of PLY type " + ply_type_name(type);
      }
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
void read_ply_body(const std::filesystem::path& path, const PlyHeader& header, Source& source, OnRow&& on_row) {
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
               what + " in element '" + element.name + "' entry " + std::to_string(entry) + " of " +
                   std::to_string(element.count) + ", property '" + property.name + "'");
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
      const bool known = k == x || k == y || k == z || k == nx || k == ny || k == nz || k == red || k == green ||
                         k == blue || e.properties[i].name == "alpha" || e.properties[i].name == "a" ||
                         e.properties[i].name == "diffuse_alpha";
      if (!known && !e.properties[i].is_list) {
        value = k;
        break;
      }
    }
  }
  Color color(const PlyRow& row) const {
    if (float_colors) return color_from_unit(row.scalars[red], row.scalars[green], row.scalars[blue]);
    // A colour property may be declared float next to uchar ones; NaN there is black (clamping it
    // would keep the NaN, and converting a NaN to an integer is undefined: found by fuzz_mesh).
    const auto channel = [&](int p) {
      const double v = row.scalars[p];
      return static_cast<std::uint8_t>(std::isnan(v) ? 0.0 : std::clamp(v, 0.0, 255.0));
    };
    return {channel(red), channel(green), channel(blue)};
  }
};

}  // namespace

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
    fail(path, 0,
         "the 'vertex' element announces " + std::to_string(num_vertices) +
             " vertices, more than reconplan can index (2^31 - 1); split the file");
  }
  if (layout.value >= 0) out.value_name = vertex_it->properties[layout.value].name;
  std::vector<int> polygon;
  const auto on_row = [&](const PlyElement& element, std::uint64_t entry, const PlyRow& row, std::size_t line) {
    if (&element == vertex_element) {
      if (std::string problem = vertex_problem(row.scalars[layout.x], row.scalars[layout.y], row.scalars[layout.z]);
          !problem.empty()) {
        fail(path, line, "vertex " + std::to_string(entry) + " " + problem);
      }
      out.file.positions.emplace_back(row.scalars[layout.x], row.scalars[layout.y], row.scalars[layout.z]);
      if (layout.nx >= 0) {
        out.normals.emplace_back(static_cast<float>(row.scalars[layout.nx]), static_cast<float>(row.scalars[layout.ny]),
                                 static_cast<float>(row.scalars[layout.nz]));
      }
      if (layout.red >= 0) out.file.mesh.vertex_colors.push_back(layout.color(row));
      if (layout.value >= 0) out.values.push_back(static_cast<float>(row.scalars[layout.value]));
    } else if (&element == face_element) {
      const std::vector<double>& indices = row.lists[face_list];
      if (indices.size() < 3) {
        fail(path, line,
             "face " + std::to_string(entry) + " has " + std::to_string(indices.size()) +
                 " vertices (at least 3 needed)");
      }
      polygon.clear();
      for (double index : indices) {
        if (index < 0 || index >= static_cast<double>(num_vertices)) {
          fail(path, line,
               "face " + std::to_string(entry) + " has vertex index " + std::to_string(static_cast<long long>(index)) +
                   " out of range (the file has " + std::to_string(num_vertices) + " vertices)");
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

}  // namespace mesh_formats

PointCloud read_point_cloud_ply(const std::filesystem::path& path) {
  mesh_formats::PlyData data = mesh_formats::read_ply(path);  // by content: the header says whether it is a PLY
  PointCloud cloud;
  cloud.origin = automatic_origin_for(data.file.positions);
  cloud.positions = to_local_float(data.file.positions, cloud.origin);
  cloud.normals = std::move(data.normals);
  cloud.colors = std::move(data.file.mesh.vertex_colors);
  cloud.values = std::move(data.values);
  if (!data.value_name.empty()) cloud.value_name = data.value_name;
  return cloud;
}

}  // namespace reconplan
