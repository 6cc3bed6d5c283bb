#pragma once
// A configuration tree that remembers, for every node, the file, line and column it came from,
// through `base:` inheritance and `--set` overrides, so that every error can point at the source.
//
// Loading rules (load_config):
//   - A top-level `base: other.yaml` names the config this file extends, relative to the file.
//     `base: default.yaml` falls back to the embedded default when no such file exists there.
//   - A config that names no base implicitly extends the embedded default (configs/default.yaml,
//     compiled into the core), so a file only needs the values it changes.
//   - Merging: maps merge key by key; anything else replaces. Two exceptions make plugin sections
//     behave: a map whose `plugin:` differs from the base's replaces the base section entirely
//     (the old plugin's parameters would be unknown to the new one), and a map without `plugin:`
//     merged onto a scalar shorthand (`optimizer: simplex`) keeps the name as `plugin:`.
//   - `--set a.b.c=value` is merged the same way (value parsed as YAML, location "--set").
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "reconplan/config/source_location.h"

namespace reconplan {

class ConfigNode {
 public:
  enum class Kind { Null, Scalar, Sequence, Map };

  ConfigNode() = default;
  static ConfigNode scalar(std::string value, SourceLocation where);
  /// A scalar that was quoted in YAML: always a string (to_json/to_yaml keep it a string).
  static ConfigNode quoted_scalar(std::string value, SourceLocation where);
  static ConfigNode sequence(std::vector<ConfigNode> items, SourceLocation where);
  static ConfigNode map(SourceLocation where);
  /// An empty value (`key:` or `key: ~`) that remembers where it was written.
  static ConfigNode null(SourceLocation where);

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::Null; }
  bool is_scalar() const { return kind_ == Kind::Scalar; }
  bool is_sequence() const { return kind_ == Kind::Sequence; }
  bool is_map() const { return kind_ == Kind::Map; }
  const SourceLocation& location() const { return where_; }

  /// Scalar text (throws ConfigError at location() if not a scalar).
  const std::string& text() const;
  /// Typed conversions; each throws ConfigError "file:line:col: <what> expected, got '<text>'".
  double as_double() const;
  std::int64_t as_int() const;
  bool as_bool() const;
  const std::string& as_string() const { return text(); }
  bool is_quoted() const { return quoted_; }

  /// Map access, keys in file order.
  std::vector<std::string> keys() const;
  bool has(std::string_view key) const;
  const ConfigNode* find(std::string_view key) const;      ///< nullptr if absent
  /// Throws ConfigError "<location>: missing key '<key>'" if absent.
  const ConfigNode& at(std::string_view key) const;
  /// Where the key itself was written (the value's location if not recorded).
  SourceLocation key_location(std::string_view key) const;
  /// Inserts or replaces (keeps the order of first insertion). The key's location is the value's.
  void set(const std::string& key, ConfigNode value);
  void set(const std::string& key, ConfigNode value, SourceLocation key_where);
  void erase(std::string_view key);

  const std::vector<ConfigNode>& items() const { return items_; }

  nlohmann::json to_json() const;  ///< scalars become numbers/bools where they parse as such
  std::string to_yaml() const;

 private:
  Kind kind_ = Kind::Null;
  SourceLocation where_;
  std::string text_;
  bool quoted_ = false;
  std::vector<ConfigNode> items_;
  std::vector<std::pair<std::string, ConfigNode>> entries_;
  std::vector<SourceLocation> key_locations_;  ///< parallel to entries_
};

/// Parses a YAML file into a ConfigNode (YAML syntax errors become ConfigError with file:line:col).
ConfigNode parse_yaml_file(const std::filesystem::path& path);
ConfigNode parse_yaml_string(const std::string& text, const std::string& source_name);

/// Recursively merges `overlay` onto `base`: maps merge key by key, anything else replaces.
void merge_config(ConfigNode& base, const ConfigNode& overlay);

/// Loads a config with inheritance: a top-level `base: other.yaml` (relative to the file) is
/// loaded first and the file merged onto it (chains allowed, cycles are an error). Then each
/// override "a.b.c=value" (value parsed as YAML) is applied with location "--set".
ConfigNode load_config(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});
/// The embedded default configuration (configs/default.yaml compiled into the core).
ConfigNode default_config(const std::vector<std::string>& overrides = {});
/// Applies "a.b.c=value" overrides to a loaded tree.
void apply_overrides(ConfigNode& root, const std::vector<std::string>& overrides);

/// Writes the fully resolved config as YAML (e.g. <output_dir>/config.yaml), headed by a comment
/// that names where it came from. Throws InputError if the file cannot be written.
void write_resolved_config(const ConfigNode& root, const std::filesystem::path& file,
                           const std::string& origin = {});

}  // namespace reconplan
