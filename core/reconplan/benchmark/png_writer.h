#pragma once
// A minimal PNG encoder (8-bit greyscale or RGB, zlib-compressed, filter type 0 per row) for the
// rendered benchmark images; no image library needed.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace reconplan {

struct Image8 {
  int width = 0, height = 0, channels = 1;  ///< channels: 1 (grey) or 3 (RGB)
  std::vector<std::uint8_t> pixels;         ///< row-major, channels interleaved, top row first
};

/// The PNG file contents. Throws Error for inconsistent sizes or channel counts.
std::string encode_png(const Image8& image);
/// Writes encode_png to a file; throws InputError if it cannot be written.
void write_png(const std::filesystem::path& path, const Image8& image);

}  // namespace reconplan
