#pragma once
// The output directory of a run, written so that no work is lost and nothing looks complete that
// is not:
//   - a lock (<parent>/.<name>.lock, flock) stops a second run from writing the same directory;
//   - the run writes into a staging directory next to the target (<parent>/.<name>.incomplete), on
//     the same file system, so that
//   - commit() puts it in place with renames only: an earlier complete output survives until the
//     new one is complete, and no stale file of an earlier run survives it;
//   - keep_partial() (an interrupted run) moves what finished to <target>.partial, never over the
//     target; a run that fails otherwise removes its staging directory.
#include <filesystem>

namespace reconplan {

class StagedOutputDirectory {
 public:
  /// Checks the target (not an existing file), creates its parent, takes the lock and creates
  /// an empty staging directory. Throws InputError naming the path and what to do.
  explicit StagedOutputDirectory(std::filesystem::path target);
  ~StagedOutputDirectory();
  StagedOutputDirectory(const StagedOutputDirectory&) = delete;
  StagedOutputDirectory& operator=(const StagedOutputDirectory&) = delete;

  /// Where the run writes.
  const std::filesystem::path& staging() const { return staging_; }
  /// Where the outputs end up.
  const std::filesystem::path& target() const { return target_; }
  /// Where an interrupted run's outputs are kept.
  std::filesystem::path partial() const;

  /// Replaces the target by the staging directory. Throws Error if a rename fails (the earlier
  /// output is then still in place or restored).
  void commit();
  /// Moves the staging directory to partial(), replacing an earlier partial one; returns it.
  std::filesystem::path keep_partial();

 private:
  std::filesystem::path target_, staging_;
  int lock_fd_ = -1;
  bool done_ = false;
};

}  // namespace reconplan
