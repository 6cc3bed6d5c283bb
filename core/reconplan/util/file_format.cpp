#include "reconplan/util/file_format.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <string>
#include <string_view>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

// Enough to see the magic bytes, a LAS header's point format and the first lines of a text file.
constexpr std::size_t kSniffBytes = 4096;

std::string head_of(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string() + ": is a directory, not a file (give the path of the input file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the file (" + std::string(std::strerror(errno)) + ")");
  std::string head(kSniffBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool starts_with_keyword(std::string_view text, std::string_view keyword) {
  if (text.substr(0, keyword.size()) != keyword) return false;
  return text.size() == keyword.size() || std::isspace(static_cast<unsigned char>(text[keyword.size()]));
}

/// The first line that is neither blank nor a '#' comment.
std::string_view first_statement(std::string_view text) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first != std::string_view::npos && line[first] != '#') return line.substr(first);
    start = end + 1;
  }
  return {};
}

}  // namespace

bool las_is_compressed(std::string_view header) {
  constexpr std::size_t kPointFormatByte = 104;
  if (header.size() <= kPointFormatByte) return false;
  return (static_cast<unsigned char>(header[kPointFormatByte]) & 0xC0u) != 0;
}

const char* file_format_name(FileFormat format) {
  switch (format) {
    case FileFormat::Ply: return "PLY";
    case FileFormat::Obj: return "OBJ";
    case FileFormat::Off: return "OFF";
    case FileFormat::Las: return "LAS";
    case FileFormat::Laz: return "LAZ";
    case FileFormat::CityJson: return "CityJSON";
    case FileFormat::Tiff: return "TIFF";
    case FileFormat::Unknown: return "unknown";
  }
  return "unknown";
}

FileFormat detect_file_format(const std::filesystem::path& path) {
  const std::string head = head_of(path);
  const std::string_view h(head);
  if (h.substr(0, 4) == "LASF") return las_is_compressed(h) ? FileFormat::Laz : FileFormat::Las;
  if (starts_with_keyword(h, "ply")) return FileFormat::Ply;
  if (h.substr(0, 4) == std::string_view("II*\0", 4) || h.substr(0, 4) == std::string_view("MM\0*", 4) ||
      h.substr(0, 4) == std::string_view("II+\0", 4) || h.substr(0, 4) == std::string_view("MM\0+", 4))
    return FileFormat::Tiff;  // classic and BigTIFF
  const std::string_view statement = first_statement(h);
  if (starts_with_keyword(statement, "OFF") || starts_with_keyword(statement, "COFF")) return FileFormat::Off;
  if (statement.substr(0, 1) == "{" && h.find("\"CityJSON\"") != std::string_view::npos) return FileFormat::CityJson;
  for (const char* keyword : {"v", "vn", "vt", "f", "o", "g", "mtllib", "usemtl", "s"})
    if (starts_with_keyword(statement, keyword)) return FileFormat::Obj;
  const std::string ext = lower(path.extension().string());
  if (ext == ".obj") return FileFormat::Obj;
  if (ext == ".laz") return FileFormat::Laz;
  return FileFormat::Unknown;
}

}  // namespace reconplan
