#pragma once
// The output directory of a run, written so that no work is lost and nothing looks complete that
// is not:
//   - a lock (<parent>/.<name>.lock, flock) stops a second run from writing the same directory;
//   - the run writes into a staging directory next to the target (<parent>/.<name>.incomplete), on
//     the same file system, so that
//   - commit() puts it in place with renames only: an earlier complete output survives until the
//     new one is complete, and no stale file of an earlier run survives it;
//   - keep_partial() (an interrupted run) moves what finished to <target>.partial, never over the
//     target; a run that fails otherwise removes its staging directory;
//   - the lock file is removed when the run ends (a run killed with SIGKILL leaves it; the next
//     run takes it over).
// Used by every command that writes a directory: plan, evaluate, proxy, export.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace reconplan {

class StagedOutputDirectory {
 public:
  /// Checks the target (not an existing file; an existing directory only if it is empty or holds
  /// `marker`, the file every output of the command has, or a plan's resolved config.yaml),
  /// creates its parent, takes the lock and creates an empty staging directory. Throws InputError
  /// naming the path and what to do.
  explicit StagedOutputDirectory(std::filesystem::path target, std::string marker = "summary.json");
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

  /// Replaces the staging directory by `to` at the start of every string of `json` (a summary
  /// names the files where they end up): to = target() by default.
  void rebase_paths(nlohmann::json& json, const std::filesystem::path& to = {}) const;

  /// Throws InputError if `input` (a file or directory the command reads) is the target or lies
  /// inside it: replacing the target as a whole would delete it. `role` names it, e.g. "--input".
  void refuse_to_replace(const std::filesystem::path& input, const std::string& role) const;

 private:
  std::filesystem::path target_, staging_, lock_path_;
  std::vector<std::filesystem::path> created_parents_;  ///< outermost first; removed again on failure
  int lock_fd_ = -1;
  bool done_ = false;
};

}  // namespace reconplan
