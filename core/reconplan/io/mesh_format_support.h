#pragma once
// What the mesh format readers and writers (obj_format, off_format, ply_reader, ply_writer) share:
// the mesh as the file gives it, whole-file reading and writing, the one error style, tokenising
// text lines and the checks every reader applies to a vertex. Internal to io/; the public API is
// mesh_io.h.
//
// Readers load the whole file into memory and parse it in one pass. Every problem becomes one
// InputError "path:line: what is wrong" (binary PLY data has no lines: "path: ... element N").
// Writers format into memory and write once, so a failed write never leaves half a header behind
// unnoticed.
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "reconplan/geometry/local_frame.h"
#include "reconplan/geometry/mesh.h"

namespace reconplan::mesh_formats {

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

std::string lower_extension(const std::filesystem::path& path);

/// Throws InputError "path:line: message" ("path: message" for line 0).
[[noreturn]] void fail(const std::filesystem::path& path, std::size_t line, const std::string& message);

std::string read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, const std::string& data);

// The tokenising helpers run once per character or token of a city-size file: inline.
inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

/// Splits one line into whitespace-separated tokens.
inline void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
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

inline std::string_view strip_comment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

template <class T>
bool parse_number(std::string_view token, T& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);  // from_chars rejects '+'
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

/// The token in single quotes, for error messages.
std::string quoted(std::string_view token);

/// Empty if the vertex is usable, else what is wrong with it.
std::string vertex_problem(double x, double y, double z);

Color color_from_unit(double r, double g, double b);

template <class T>
void append_number(std::string& out, T value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);  // shortest round trip
  out.append(buffer, result.ptr);
}

}  // namespace reconplan::mesh_formats
