#include "reconplan/pipeline/output_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;

fs::path sibling(const fs::path& target, const std::string& prefix, const std::string& suffix) {
  return target.parent_path() / (prefix + target.filename().string() + suffix);
}

/// Whether replacing `dir` as a whole loses nothing but an earlier run: it is empty or holds a
/// reconplan output (the command's marker file or a plan's resolved config.yaml). Anything else
/// may be the user's data (`-o .` in a folder of inputs) and is never replaced.
bool replaceable(const fs::path& dir, const std::string& marker) {
  std::error_code ec;
  if (fs::is_empty(dir, ec)) return true;
  if (fs::is_regular_file(dir / marker, ec)) return true;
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

/// The same file as `fd` is still at `path`: a run that ends removes its lock file, so a run that
/// opened the file just before that holds a lock on a file nobody else sees and must open it anew.
bool still_named(int fd, const fs::path& path) {
  struct stat held {}, named {};
  return ::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
         held.st_ino == named.st_ino;
}

/// `inside` is `dir` or lies below it (both made absolute, symbolic links resolved where they exist).
bool is_within(const fs::path& inside, const fs::path& dir) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(fs::absolute(inside), ec);
  const fs::path b = fs::weakly_canonical(fs::absolute(dir), ec);
  auto [end_b, end_a] = std::mismatch(b.begin(), b.end(), a.begin(), a.end());
  if (end_b == b.end()) return true;
  // "out/" canonicalises with an empty last element.
  return std::next(end_b) == b.end() && end_b->empty() && end_a == a.end();
}

}  // namespace

StagedOutputDirectory::StagedOutputDirectory(fs::path target, std::string marker) {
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
  if (fs::is_directory(status) && !replaceable(target_, marker)) {
    throw InputError("output directory '" + target_.string() + "' is not empty and holds no earlier reconplan output (no " +
                     marker + "); reconplan replaces its output directory as a whole, so choose a new or empty one "
                     "with -o DIR / output_dir");
  }
  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  // The parents this run creates, outermost first: a run that fails removes them again (when still
  // empty), so a mistyped input leaves no empty out/... behind.
  for (fs::path p = parent; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_parents_.insert(created_parents_.begin(), p);
    if (!p.has_parent_path() || p.parent_path() == p) break;
  }
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent)) {
    throw InputError("cannot create the output directory '" + target_.string() + "': " +
                     (ec ? ec.message() : std::string("its parent is not a directory")) +
                     " (set output_dir in the config or pass -o DIR)");
  }

  const fs::path lock_path = sibling(target_, ".", ".lock");
  for (int attempt = 0;; ++attempt) {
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
    if (still_named(lock_fd_, lock_path)) break;
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (attempt == 100) throw Error("cannot take the lock file '" + lock_path.string() + "': it keeps being replaced");
  }
  lock_path_ = lock_path;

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
  if (lock_fd_ >= 0) {
    // Removed while still held, so that no other run can lock this file after it is gone from
    // the directory (a run that opened it before waits for nothing: still_named() sends it to a
    // fresh file).
    ::unlink(lock_path_.c_str());
    ::close(lock_fd_);
  }
  if (!done_) {
    std::error_code ec;
    for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) {
      if (!fs::remove(*it, ec)) break;  // not empty (or gone): it and its parents stay
    }
  }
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

void StagedOutputDirectory::rebase_paths(nlohmann::json& json, const fs::path& to) const {
  const std::string from = staging_.string(), replacement = (to.empty() ? target_ : to).string();
  if (json.is_string()) {
    const std::string& text = json.get_ref<const std::string&>();
    if (text.compare(0, from.size(), from) == 0) json = replacement + text.substr(from.size());
  } else if (json.is_structured()) {
    for (auto& item : json) rebase_paths(item, to);
  }
}

void StagedOutputDirectory::refuse_to_replace(const fs::path& input, const std::string& role) const {
  if (!input.empty() && is_within(input, target_)) {
    throw InputError("output directory '" + target_.string() + "' holds the " + role + " '" + input.string() +
                     "'; reconplan replaces its output directory as a whole, so choose another with -o DIR");
  }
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
