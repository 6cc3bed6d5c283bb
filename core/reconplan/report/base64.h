#pragma once
// Base64 (RFC 4648, with padding): how the report embeds its binary buffers in the page.
#include <cstddef>
#include <span>
#include <string>

namespace reconplan::report {

std::string base64_encode(std::span<const std::byte> bytes);

}  // namespace reconplan::report
