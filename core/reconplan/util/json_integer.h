#pragma once
// Integers read from JSON files. nlohmann's get<Int>() converts a floating-point value (3.3e95)
// with a cast that is undefined behaviour out of range, and a negative integer into an unsigned
// type by wrapping; a file's counts, indices and EPSG codes go through these checks instead.
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "reconplan/util/error.h"

namespace reconplan {

/// `value` as an Int: a JSON integer within Int's range, else InputError
/// "<what>: expected an integer from MIN to MAX, found ...".
template <typename Int>
Int json_integer(const nlohmann::json& value, const std::string& what) {
  if (value.is_number_unsigned()) {
    const auto u = value.get<std::uint64_t>();
    if (std::in_range<Int>(u)) return static_cast<Int>(u);
  } else if (value.is_number_integer()) {
    const auto i = value.get<std::int64_t>();
    if (std::in_range<Int>(i)) return static_cast<Int>(i);
  }
  throw InputError(what + ": expected an integer from " + std::to_string(std::numeric_limits<Int>::min()) + " to " +
                   std::to_string(std::numeric_limits<Int>::max()) + ", found " +
                   (value.is_number() ? value.dump() : std::string(value.type_name())));
}

/// object[key] as an Int (json_integer), or `fallback` where the object has no such member.
template <typename Int>
Int json_integer_or(const nlohmann::json& object, const char* key, Int fallback, const std::string& what) {
  if (!object.is_object()) return fallback;
  const auto it = object.find(key);
  return it == object.end() ? fallback : json_integer<Int>(*it, what + " '" + key + "'");
}

}  // namespace reconplan
