#pragma once
// The readers of reconplan take file paths (they check the extension and read the whole file), so
// a fuzz input is written to a file in memory-backed /dev/shm first: one file per process
// (write_input), or a plan directory per process (scratch_dir) for the targets that read one.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace reconplan::fuzz {

/// Writes `size` bytes to `path` (truncating it); aborts if that fails (a broken harness, not a finding).
inline void write_file(const std::filesystem::path& path, const char* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  write_file(path, text.data(), text.size());
}

/// A per-process directory in memory-backed /dev/shm for targets that read a plan directory.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const std::filesystem::path base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
  const std::filesystem::path dir = base / ("reconplan-fuzz-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

/// views.csv of eight views (indices 0-7), beside the fuzzed files of a plan directory.
inline const char* const kEightViewsCsv =
    "id,x,y,z,yaw_deg,pitch_deg\n0,-20,-20,25,0,-90\n1,0,-20,25,0,-90\n2,20,-20,25,0,-90\n3,-20,0,25,0,-90\n"
    "4,0,0,25,0,-90\n5,20,0,25,0,-90\n6,-20,20,25,0,-90\n7,0,20,25,0,-90\n";

/// A plan directory for this process (scratch_dir) with kEightViewsCsv as its views.csv, written
/// once: the targets that read a plan back fuzz the files beside it.
inline std::filesystem::path plan_dir_with_eight_views(const std::string& name) {
  const std::filesystem::path dir = scratch_dir(name);
  write_file(dir / "views.csv", kEightViewsCsv);
  return dir;
}

inline std::filesystem::path write_input(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  const std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
  const std::filesystem::path path = dir / ("reconplan-fuzz-" + std::to_string(::getpid()) + extension);
  write_file(path, reinterpret_cast<const char*>(data), size);
  return path;
}

}  // namespace reconplan::fuzz
