#pragma once
// The readers of reconplan take file paths (they check the extension and read the whole file), so
// a fuzz input is written to a file in memory-backed /dev/shm first. One file per process.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace reconplan::fuzz {

inline std::filesystem::path write_input(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  const std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
  const std::filesystem::path path = dir / ("reconplan-fuzz-" + std::to_string(::getpid()) + extension);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

}  // namespace reconplan::fuzz
