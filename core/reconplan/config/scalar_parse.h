#pragma once
// Strict parsing of YAML scalar text into numbers and booleans, shared by ConfigNode's typed
// accessors and parameter binding so that both accept exactly the same spellings.
#include <cstdint>
#include <optional>
#include <string_view>

namespace reconplan::detail {

/// Decimal integer with optional sign; the whole text must be consumed.
std::optional<std::int64_t> parse_int(std::string_view text);
/// Decimal or scientific real, integers included; YAML's .inf/-.inf/.nan spellings too.
std::optional<double> parse_real(std::string_view text);
/// true/false, yes/no, on/off in lower, Title or UPPER case (the YAML 1.1 booleans).
std::optional<bool> parse_bool(std::string_view text);

}  // namespace reconplan::detail
