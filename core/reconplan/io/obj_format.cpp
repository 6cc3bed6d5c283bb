#include "reconplan/io/obj_format.h"

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace reconplan::mesh_formats {
namespace {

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

}  // namespace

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

}  // namespace reconplan::mesh_formats
