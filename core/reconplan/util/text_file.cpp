#include "reconplan/util/text_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "reconplan/util/error.h"

namespace reconplan {

void write_text_file(const std::filesystem::path& path, std::string_view text) {
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw Error(path.string() + ": cannot open for writing (" + std::strerror(errno) +
                "); check that the directory exists and is writable");
  }
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  errno = 0;
  out.close();  // the data of a small file reach the disk only here
  if (!out) {
    const int error = errno;
    throw Error(path.string() + ": write failed (" + (error ? std::strerror(error) : "I/O error") +
                "; disk full?)");
  }
}

std::string json_text(const nlohmann::json& json, int indent) {
  return json.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

void write_json_file(const std::filesystem::path& path, const nlohmann::json& json, int indent) {
  write_text_file(path, json_text(json, indent) + "\n");
}

}  // namespace reconplan
