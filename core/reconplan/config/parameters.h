#pragma once
// Typed parameter schemas and their binding to configuration sections. Every plugin declares a
// schema (as Mitsuba's Properties, every key that is not in the schema is an error); core sections
// (scene, sampling, airspace, ...) use the same mechanism, so all errors look alike:
//   configs/x.yaml:12:5: optimizer 'simplex': unknown parameter 'max_iteration' (did you mean 'max_iterations'?)
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "reconplan/config/config_node.h"

namespace reconplan {

enum class ParamType { Bool, Int, Real, String, RealList };
const char* param_type_name(ParamType type);

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Real;
  std::optional<ParamValue> default_value;   ///< none: the parameter is required
  std::optional<double> min_value;           ///< inclusive (Int, Real, each RealList element)
  std::optional<double> max_value;           ///< inclusive
  bool min_exclusive = false;                ///< min_value itself is not allowed (e.g. (0, 1])
  std::vector<std::string> choices;          ///< allowed values of a String (empty: any)
  std::string unit;                          ///< e.g. "m", "deg", "s"; empty if none
  std::string doc;                           ///< one line

  // Fluent setters used when declaring a schema.
  ParamSpec& min(double v) { min_value = v; return *this; }
  ParamSpec& max(double v) { max_value = v; return *this; }
  ParamSpec& range(double lo, double hi) { min_value = lo; max_value = hi; return *this; }
  /// Values strictly greater than v (a fraction that must not be 0).
  ParamSpec& above(double v) { min_value = v; min_exclusive = true; return *this; }
  ParamSpec& one_of(std::vector<std::string> values) { choices = std::move(values); return *this; }
  ParamSpec& with_unit(std::string u) { unit = std::move(u); return *this; }
  ParamSpec& describe(std::string d) { doc = std::move(d); return *this; }
};

/// Ordered list of parameter specs. Example:
///   ParameterSchema s;
///   s.real("k1", 32.0).min(0).describe("steepness of the triangulation logistic w1");
///   s.integer("restarts", 8).range(1, 10000).describe("random restarts of 2-opt");
///   s.text("planner", "RRTConnect").one_of({"RRTConnect", "PRMstar"}).describe("OMPL planner");
class ParameterSchema {
 public:
  ParamSpec& boolean(const std::string& name, bool default_value);
  ParamSpec& integer(const std::string& name, std::int64_t default_value);
  ParamSpec& real(const std::string& name, double default_value);
  ParamSpec& text(const std::string& name, std::string default_value);
  ParamSpec& real_list(const std::string& name, std::vector<double> default_value);
  /// A parameter without default: binding fails if it is missing.
  ParamSpec& required(const std::string& name, ParamType type);
  /// A spec of another schema (a section composed of several structs' schemas).
  ParamSpec& append(ParamSpec spec) { return add(std::move(spec)); }

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;

 private:
  ParamSpec& add(ParamSpec spec);
  std::vector<ParamSpec> specs_;
};

/// Values bound against a schema. Getters throw Error for names not in the schema or of
/// another type (a programming error).
class ParameterSet {
 public:
  bool get_bool(const std::string& name) const;
  std::int64_t get_int(const std::string& name) const;
  double get_real(const std::string& name) const;
  const std::string& get_string(const std::string& name) const;
  const std::vector<double>& get_real_list(const std::string& name) const;

  bool was_given(const std::string& name) const;          ///< set in the config (not defaulted)
  SourceLocation location(const std::string& name) const; ///< where it was set, "<default>" if not
  /// Context for errors raised later about this section, e.g. "optimizer 'simplex'".
  const std::string& owner() const { return owner_; }
  /// A ConfigError for a value that is valid in itself but inconsistent with others:
  /// "<location of name>: <owner>: <message>".
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;

  nlohmann::json to_json() const;

  // Used by bind_parameters and tests.
  void set(const std::string& name, ParamValue value, SourceLocation where, bool given);
  void set_owner(std::string owner) { owner_ = std::move(owner); }

 private:
  struct Entry {
    ParamValue value;
    SourceLocation where;
    bool given = false;
  };
  const Entry& entry(const std::string& name) const;
  std::vector<std::pair<std::string, Entry>> entries_;
  std::string owner_;
};

/// Binds a map node (or a null node: all defaults) against a schema. `ignored_keys` are skipped
/// (e.g. "plugin"). Rejects, each as ConfigError with file:line:col and the owner's name:
/// unknown keys (suggesting the nearest valid key), missing required keys, wrong types, values
/// out of range or not among the choices.
ParameterSet bind_parameters(const ParameterSchema& schema, const ConfigNode& node,
                             const std::string& owner, const std::vector<std::string>& ignored_keys = {});
/// All defaults (throws if the schema has required parameters).
ParameterSet default_parameters(const ParameterSchema& schema, const std::string& owner);

/// A value as it would be written in YAML ("2.5", "true", "[1, 2]", "RRTConnect").
std::string param_value_text(const ParamValue& value);
/// The allowed values of a spec: "[1, 10000]", "(0, 1]", ">= 0", "<= 5", "one of a, b", or empty.
std::string param_constraint_text(const ParamSpec& spec);
/// Checks a value set in code (not read from a config) against its spec: finite, in range, among
/// the choices. Throws ConfigError "<owner>: parameter '<name>': <what> (<how to fix>)".
void check_parameter_value(const ParamSpec& spec, const ParamValue& value, const std::string& owner);

/// The closest of `candidates` to `word` by edit distance, or empty if none is reasonably close.
std::string nearest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace reconplan
