#include "reconplan/io/off_format.h"

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace reconplan::mesh_formats {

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
  if (counts.size() < 2 || !parse_number(counts[0], num_vertices) || !parse_number(counts[1], num_faces) ||
      num_vertices < 0 || num_faces < 0) {
    fail(path, counts_line, "expected 'vertices faces edges' counts");
  }
  // Compared one by one first: the sum of two huge counts would overflow.
  const auto lines_left = static_cast<long long>(lines.size() - next);
  if (num_vertices > lines_left || num_faces > lines_left || num_vertices + num_faces > lines_left) {
    fail(path, lines.back().number,
         "file ends early: the header announces " + std::to_string(num_vertices) + " vertices and " +
             std::to_string(num_faces) + " faces");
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
      mesh.vertex_colors.push_back(unit ? color_from_unit(v[3], v[4], v[5])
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
                 std::to_string(num_vertices) + " vertices, valid 0.." + std::to_string(num_vertices - 1) + ")");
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

}  // namespace reconplan::mesh_formats
