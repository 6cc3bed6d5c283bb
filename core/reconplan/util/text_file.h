#pragma once
// Checked output files. A std::ofstream buffers small files completely and writes them only when
// it is closed (often in its destructor, where nobody looks), so an unchecked `ofstream << text`
// reports success on a full disk. These helpers close explicitly and check every step.
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace reconplan {

/// Writes `text` to `path`, replacing it. Throws Error naming the path and the system's reason
/// (no such directory, permission denied, no space left on device).
void write_text_file(const std::filesystem::path& path, std::string_view text);

/// JSON text for a file. Strings that are not UTF-8 (a Latin-1 file name in a path, which
/// nlohmann::json refuses to dump: type_error 316) get U+FFFD for the bad bytes instead of
/// failing at the end of a long run.
std::string json_text(const nlohmann::json& json, int indent = 2);

/// write_text_file(path, json_text(json, indent) + "\n").
void write_json_file(const std::filesystem::path& path, const nlohmann::json& json, int indent = 2);

}  // namespace reconplan
