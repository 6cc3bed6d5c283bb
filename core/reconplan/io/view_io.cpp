#include "reconplan/io/view_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

constexpr std::array<const char*, 5> kColumns = {"x", "y", "z", "yaw_deg", "pitch_deg"};

[[noreturn]] void fail(const std::string& source, std::size_t line, const std::string& message) {
  throw InputError(source + (line > 0 ? ":" + std::to_string(line) : "") + ": " + message);
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_csv(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

/// Checks the values of one view and builds it; `where` prefixes messages.
ViewPose make_view(const std::array<double, 5>& v, const std::string& source, std::size_t line,
                   const std::string& where) {
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) fail(source, line, where + kColumns[k] + " is not finite");
  }
  // Positions this far out are no place on Earth in a local or projected frame, and they overflow
  // the single-precision geometry of the ray tracers (Embree asserts on them).
  constexpr double kMaxCoordinateM = 1e8;
  for (std::size_t k = 0; k < 3; ++k) {
    if (std::abs(v[k]) > kMaxCoordinateM) {
      std::ostringstream s;
      s << where << kColumns[k] << " = " << v[k] << " is beyond +-1e8 m (views are in local ENU metres)";
      fail(source, line, s.str());
    }
  }
  if (v[4] < -90.0 || v[4] > 90.0) {
    std::ostringstream s;
    s << where << "pitch_deg " << v[4] << " is outside [-90, 90] (-90 = nadir, 0 = horizon)";
    fail(source, line, s.str());
  }
  ViewPose pose;
  pose.position = Vec3d(v[0], v[1], v[2]);
  pose.yaw_deg = v[3];
  pose.pitch_deg = v[4];
  return pose;
}

void append_double(std::string& out, double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);  // shortest round trip
  out.append(buffer, result.ptr);
}

/// Line of each element of the top-level "views" array in (already valid) JSON text, so that
/// errors in a view can name its line.
std::vector<std::size_t> view_lines(const std::string& text) {
  std::vector<std::size_t> lines;
  std::size_t line = 1;
  int depth = 0;
  bool in_string = false, escaped = false;
  std::string last_key, current_string;
  bool in_views = false, expect_element = false;
  int views_depth = -1;
  for (char c : text) {
    if (c == '\n') ++line;
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      } else {
        current_string += c;
      }
      continue;
    }
    const bool space = c == ' ' || c == '\t' || c == '\r' || c == '\n';
    if (space) continue;
    if (in_views && expect_element && depth == views_depth && c != ']') {
      lines.push_back(line);
      expect_element = false;
    }
    switch (c) {
      case '"':
        in_string = true;
        current_string.clear();
        break;
      case ':':
        last_key = current_string;
        break;
      case '{':
      case '[':
        ++depth;
        if (c == '[' && depth == 2 && last_key == "views" && views_depth < 0) {
          in_views = true;
          expect_element = true;
          views_depth = depth;
        }
        break;
      case '}':
      case ']':
        if (in_views && depth == views_depth) in_views = false;
        --depth;
        break;
      case ',':
        if (in_views && depth == views_depth) expect_element = true;
        break;
      default:
        break;
    }
  }
  return lines;
}

}  // namespace

std::vector<ViewPose> read_views_csv(std::istream& in, const std::string& source) {
  std::vector<ViewPose> views;
  std::array<int, 5> column_of{};
  std::size_t num_columns = 0, line_number = 0;
  bool have_header = false;
  std::string line;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view content = trim(line);
    if (content.empty() || content.front() == '#') continue;
    const std::vector<std::string_view> fields = split_csv(content);
    if (!have_header) {
      for (std::size_t k = 0; k < kColumns.size(); ++k) {
        const auto it = std::find(fields.begin(), fields.end(), std::string_view(kColumns[k]));
        if (it == fields.end()) {
          fail(source, line_number,
               "the header lacks the column '" + std::string(kColumns[k]) +
                   "' (the first line must name the columns x,y,z,yaw_deg,pitch_deg)");
        }
        column_of[k] = static_cast<int>(it - fields.begin());
      }
      num_columns = fields.size();
      have_header = true;
      continue;
    }
    if (fields.size() != num_columns) {
      fail(source, line_number,
           "expected " + std::to_string(num_columns) + " columns as in the header, found " +
               std::to_string(fields.size()));
    }
    std::array<double, 5> values{};
    for (std::size_t k = 0; k < kColumns.size(); ++k) {
      std::string_view field = fields[column_of[k]];
      if (!field.empty() && field.front() == '+') field.remove_prefix(1);
      const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), values[k]);
      if (ec != std::errc() || end != field.data() + field.size() || field.empty()) {
        fail(source, line_number,
             "column '" + std::string(kColumns[k]) + "' is not a number ('" +
                 std::string(fields[column_of[k]]) + "')");
      }
    }
    views.push_back(make_view(values, source, line_number, ""));
  }
  if (in.bad()) fail(source, 0, "read error");
  if (!have_header) fail(source, 0, "no header line (expected x,y,z,yaw_deg,pitch_deg)");
  return views;
}

std::vector<ViewPose> read_views_json(std::istream& in, const std::string& source) {
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const auto offset = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const std::size_t line = 1 + std::count(text.begin(), text.begin() + offset, '\n');
    const std::string message = e.what();
    const std::size_t detail = message.find("syntax error");
    fail(source, line,
         "invalid JSON (" + (detail == std::string::npos ? message : message.substr(detail)) + ")");
  } catch (const nlohmann::json::exception& e) {
    // A number beyond double (1e400) is out_of_range 406, not a parse_error (found by fuzz_views).
    fail(source, 0, std::string("invalid JSON (") + e.what() + ")");
  }
  if (!root.is_object() || !root.contains("views") || !root["views"].is_array()) {
    fail(source, 1, "expected an object with an array \"views\": {\"views\": [{\"x\": ..}, ..]}");
  }
  const std::vector<std::size_t> lines = view_lines(text);
  std::vector<ViewPose> views;
  const nlohmann::json& list = root["views"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::size_t line = i < lines.size() ? lines[i] : 0;
    const std::string where = "views[" + std::to_string(i) + "]: ";
    const nlohmann::json& view = list[i];
    if (!view.is_object()) fail(source, line, where + "expected an object with x, y, z, yaw_deg, pitch_deg");
    std::array<double, 5> values{};
    for (std::size_t k = 0; k < kColumns.size(); ++k) {
      const auto it = view.find(kColumns[k]);
      if (it == view.end()) fail(source, line, where + "missing '" + kColumns[k] + "'");
      if (!it->is_number()) fail(source, line, where + "'" + kColumns[k] + "' must be a number");
      values[k] = it->get<double>();
    }
    views.push_back(make_view(values, source, line, where));
  }
  return views;
}

std::vector<ViewPose> read_views(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".csv" && ext != ".json") {
    fail(path.string(), 0, "unknown view file format '" + ext + "' (use .csv or .json)");
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path.string(), 0, "is a directory, not a view file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), 0, "cannot open the view file for reading");
  return ext == ".csv" ? read_views_csv(in, path.string()) : read_views_json(in, path.string());
}

std::string views_to_csv(std::span<const ViewPose> views) {
  std::string out =
      "# reconplan views: position x,y,z in local ENU metres; yaw_deg clockwise from north; "
      "pitch_deg -90 = nadir; roll 0\n"
      "x,y,z,yaw_deg,pitch_deg\n";
  for (const ViewPose& view : views) {
    const double values[5] = {view.position.x(), view.position.y(), view.position.z(), view.yaw_deg,
                              view.pitch_deg};
    for (int k = 0; k < 5; ++k) {
      if (k > 0) out += ',';
      append_double(out, values[k]);
    }
    out += '\n';
  }
  return out;
}

std::string views_to_json(std::span<const ViewPose> views) {
  std::string out = "{\"views\": [";
  for (std::size_t i = 0; i < views.size(); ++i) {
    const nlohmann::ordered_json view = {{"x", views[i].position.x()},
                                 {"y", views[i].position.y()},
                                 {"z", views[i].position.z()},
                                 {"yaw_deg", views[i].yaw_deg},
                                 {"pitch_deg", views[i].pitch_deg}};
    out += (i == 0 ? "\n  " : ",\n  ") + view.dump();
  }
  out += views.empty() ? "]}\n" : "\n]}\n";
  return out;
}

void write_views(const std::filesystem::path& path, std::span<const ViewPose> views) {
  const std::string ext = lower_extension(path);
  if (ext != ".csv" && ext != ".json") {
    throw Error(path.string() + ": unknown view file format '" + ext + "' (use .csv or .json)");
  }
  const std::string text = ext == ".csv" ? views_to_csv(views) : views_to_json(views);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw Error(path.string() + ": cannot open for writing; check that the directory exists");
  }
  out << text;
  out.close();
  if (!out) throw Error(path.string() + ": write failed (disk full?)");
}

}  // namespace reconplan
