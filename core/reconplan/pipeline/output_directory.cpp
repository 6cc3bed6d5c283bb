#include "reconplan/pipeline/output_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include <spdlog/spdlog.h>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;

fs::path sibling(const fs::path& target, const std::string& prefix, const std::string& suffix) {
  return target.parent_path() / (prefix + target.filename().string() + suffix);
}

/// Whether replacing `dir` as a whole loses nothing but an earlier run: it is empty or holds a
/// reconplan output (its summary.json or resolved config.yaml). Anything else may be the user's
/// data (`-o .` in a folder of inputs) and is never replaced.
bool replaceable(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_empty(dir, ec)) return true;
  if (fs::is_regular_file(dir / "summary.json", ec)) return true;
  std::ifstream config(dir / "config.yaml");
  std::string first_line;
  std::getline(config, first_line);
  return first_line.rfind("# Fully resolved reconplan configuration", 0) == 0;
}

void remove_tree(const fs::path& path) {
  std::error_code ec;
  fs::remove_all(path, ec);
  if (ec) spdlog::warn("could not remove {}: {}", path.string(), ec.message());
}

}  // namespace

StagedOutputDirectory::StagedOutputDirectory(fs::path target) {
  // "out/" and "out" name the same directory; the sibling names need the last component.
  target = target.lexically_normal();
  if (target.has_filename() == false && target.has_parent_path()) target = target.parent_path();
  if (target.empty() || target == "." || target == "..") target = fs::absolute(target).lexically_normal();
  target_ = target;
  std::error_code ec;
  const fs::file_status status = fs::status(target_, ec);
  if (fs::exists(status) && !fs::is_directory(status)) {
    throw InputError("output directory '" + target_.string() +
                     "' exists and is not a directory (remove it or choose another with -o DIR / output_dir)");
  }
  if (fs::is_directory(status) && !replaceable(target_)) {
    throw InputError("output directory '" + target_.string() +
                     "' is not empty and holds no earlier reconplan output (no summary.json); reconplan replaces "
                     "its output directory as a whole, so choose a new or empty one with -o DIR / output_dir");
  }
  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent)) {
    throw InputError("cannot create the output directory '" + target_.string() + "': " +
                     (ec ? ec.message() : std::string("its parent is not a directory")) +
                     " (set output_dir in the config or pass -o DIR)");
  }

  const fs::path lock_path = sibling(target_, ".", ".lock");
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) {
    throw InputError("cannot create the lock file '" + lock_path.string() + "': " + std::strerror(errno) +
                     " (is the output directory's parent writable?)");
  }
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw InputError("output directory '" + target_.string() +
                     "' is in use by another reconplan run (wait for it or choose another with -o DIR)");
  }

  staging_ = sibling(target_, ".", ".incomplete");
  remove_tree(staging_);  // left by a run that was killed (the lock says none is running)
  fs::create_directory(staging_, ec);
  if (ec) {
    throw InputError("cannot create the output directory '" + staging_.string() + "': " + ec.message() +
                     " (set output_dir in the config or pass -o DIR)");
  }
}

StagedOutputDirectory::~StagedOutputDirectory() {
  if (!done_ && !staging_.empty()) remove_tree(staging_);
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock; the empty lock file stays (harmless)
}

fs::path StagedOutputDirectory::partial() const { return sibling(target_, "", ".partial"); }

void StagedOutputDirectory::commit() {
  std::error_code ec;
  const fs::path previous = sibling(target_, ".", ".previous");
  remove_tree(previous);
  const bool had_target = fs::exists(target_, ec);
  if (had_target) {
    fs::rename(target_, previous, ec);
    if (ec) throw Error("cannot move the earlier output '" + target_.string() + "' aside: " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    std::error_code restore;
    if (had_target) fs::rename(previous, target_, restore);
    throw Error("cannot move the finished output into place ('" + staging_.string() + "' -> '" + target_.string() +
                "'): " + ec.message() + (had_target && !restore ? "; the earlier output is unchanged" : ""));
  }
  done_ = true;
  if (had_target) remove_tree(previous);
  remove_tree(partial());  // a partial run before this one is superseded
}

fs::path StagedOutputDirectory::keep_partial() {
  const fs::path kept = partial();
  remove_tree(kept);
  std::error_code ec;
  fs::rename(staging_, kept, ec);
  if (ec) {
    spdlog::warn("could not move the partial outputs to {}: {}; they stay in {}", kept.string(), ec.message(),
                 staging_.string());
    done_ = true;
    return staging_;
  }
  done_ = true;
  return kept;
}

}  // namespace reconplan
