#include "reconplan/config/parameters.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include <nlohmann/json.hpp>

#include "reconplan/config/scalar_parse.h"
#include "reconplan/util/error.h"

namespace reconplan {

namespace {

// Shortest text that reads back as the same double ("2.5", "0.1", "1e-06").
std::string format_number(double v) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

std::string join(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string result;
  for (std::size_t i = 0; i < items.size(); ++i) result += (i ? separator : "") + items[i];
  return result;
}

std::string describe_range(const ParamSpec& spec) {
  if (spec.min_value && spec.max_value) {
    return (spec.min_exclusive ? "(" : "[") + format_number(*spec.min_value) + ", " + format_number(*spec.max_value) +
           "]";
  }
  if (spec.min_value) return (spec.min_exclusive ? "> " : ">= ") + format_number(*spec.min_value);
  return "<= " + format_number(*spec.max_value);
}

}  // namespace

std::string param_value_text(const ParamValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::int64_t>) return std::to_string(v);
        else if constexpr (std::is_same_v<T, double>) return format_number(v);
        else if constexpr (std::is_same_v<T, std::string>) return v;
        else {
          std::vector<std::string> parts;
          for (double d : v) parts.push_back(format_number(d));
          return "[" + join(parts) + "]";
        }
      },
      value);
}

std::string param_constraint_text(const ParamSpec& spec) {
  if (!spec.choices.empty()) return "one of " + join(spec.choices);
  if (!spec.min_value && !spec.max_value) return {};
  return describe_range(spec);
}

namespace {

const char* example_for(ParamType type) {
  switch (type) {
    case ParamType::Bool: return "true";
    case ParamType::Int: return "10";
    case ParamType::Real: return "2.5";
    case ParamType::String: return "name";
    case ParamType::RealList: return "[1.0, 2.0]";
  }
  return "?";
}

// All binding errors look alike: "<where>: <owner>: parameter '<name>': <what> (<how to fix>)"; a
// value set in code has no location.
[[noreturn]] void fail_param(const SourceLocation& where, const std::string& owner, const std::string& name,
                             const std::string& what, const std::string& fix) {
  const std::string prefix = where.file.empty() ? std::string() : where.str() + ": ";
  throw ConfigError(prefix + owner + ": parameter '" + name + "': " + what + " (" + fix + ")");
}

std::string got(const ConfigNode& node) {
  switch (node.kind()) {
    case ConfigNode::Kind::Null: return "no value";
    case ConfigNode::Kind::Scalar: return "'" + node.text() + "'";
    case ConfigNode::Kind::Sequence: return "a list";
    case ConfigNode::Kind::Map: return "a map";
  }
  return "?";
}

void check_range(const ParamSpec& spec, double value, const SourceLocation& where, const std::string& owner,
                 const std::string& shown) {
  if (std::isnan(value)) {
    fail_param(where, owner, spec.name, "NaN is not a valid value", "give a number");
  }
  const bool below = spec.min_value && (value < *spec.min_value || (spec.min_exclusive && value == *spec.min_value));
  const bool above = spec.max_value && value > *spec.max_value;
  if (below || above) {
    fail_param(where, owner, spec.name, shown + " is out of range " + describe_range(spec),
               "use a value " + std::string(spec.min_value && spec.max_value ? "in " : "") + describe_range(spec) +
                   (spec.unit.empty() ? "" : " " + spec.unit));
  }
}

double bind_real(const ParamSpec& spec, const ConfigNode& node, const std::string& owner) {
  const auto value = node.is_scalar() && !node.is_quoted() ? detail::parse_real(node.text()) : std::nullopt;
  if (!value) {
    fail_param(node.location(), owner, spec.name, "a number expected, got " + got(node),
               "write e.g. " + spec.name + ": " + example_for(ParamType::Real));
  }
  // .inf parses as a YAML number but is never a setting: an infinite h_max made the
  // optimizer run forever. reconplan spells "no limit" as 0.
  if (std::isinf(*value)) {  // NaN has its own message in check_range
    fail_param(node.location(), owner, spec.name, "'" + node.text() + "' is not a finite number",
               "write a finite value (0 means \"no limit\" where a limit can be switched off)");
  }
  check_range(spec, *value, node.location(), owner, node.text());
  return *value;
}

ParamValue bind_value(const ParamSpec& spec, const ConfigNode& node, const std::string& owner) {
  if (node.is_null()) {
    fail_param(node.location(), owner, spec.name, "no value given",
               spec.default_value ? "give a value or remove the key to use the default " + param_value_text(*spec.default_value)
                                  : std::string("write e.g. ") + spec.name + ": " + example_for(spec.type));
  }
  switch (spec.type) {
    case ParamType::Bool: {
      const auto value = node.is_scalar() && !node.is_quoted() ? detail::parse_bool(node.text()) : std::nullopt;
      if (!value) {
        fail_param(node.location(), owner, spec.name, "true or false expected, got " + got(node),
                   "write " + spec.name + ": true or " + spec.name + ": false");
      }
      return *value;
    }
    case ParamType::Int: {
      const auto value = node.is_scalar() && !node.is_quoted() ? detail::parse_int(node.text()) : std::nullopt;
      if (!value) {
        fail_param(node.location(), owner, spec.name, "an integer expected, got " + got(node),
                   "write a whole number, e.g. " + spec.name + ": " + example_for(ParamType::Int));
      }
      check_range(spec, static_cast<double>(*value), node.location(), owner, node.text());
      return *value;
    }
    case ParamType::Real: return bind_real(spec, node, owner);
    case ParamType::String: {
      if (!node.is_scalar()) {
        fail_param(node.location(), owner, spec.name, "a text value expected, got " + got(node),
                   "write e.g. " + spec.name + ": " +
                       (spec.choices.empty() ? std::string(example_for(ParamType::String)) : spec.choices.front()));
      }
      const std::string& text = node.text();
      if (!spec.choices.empty() && std::find(spec.choices.begin(), spec.choices.end(), text) == spec.choices.end()) {
        const std::string near = nearest_match(text, spec.choices);
        fail_param(node.location(), owner, spec.name,
                   "'" + text + "' is not one of " + join(spec.choices),
                   near.empty() ? "use one of " + join(spec.choices) : "did you mean '" + near + "'?");
      }
      return text;
    }
    case ParamType::RealList: {
      if (!node.is_sequence()) {
        fail_param(node.location(), owner, spec.name, "a list of numbers expected, got " + got(node),
                   "write e.g. " + spec.name + ": " + example_for(ParamType::RealList));
      }
      std::vector<double> values;
      values.reserve(node.items().size());
      for (const auto& item : node.items()) values.push_back(bind_real(spec, item, owner));
      return values;
    }
  }
  throw Error("bind_value: unknown parameter type");
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

ParamType type_of(const ParamValue& value) {
  switch (value.index()) {
    case 0: return ParamType::Bool;
    case 1: return ParamType::Int;
    case 2: return ParamType::Real;
    case 3: return ParamType::String;
    default: return ParamType::RealList;
  }
}

}  // namespace

const char* param_type_name(ParamType type) {
  switch (type) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Real: return "real";
    case ParamType::String: return "string";
    case ParamType::RealList: return "real list";
  }
  return "?";
}

void check_parameter_value(const ParamSpec& spec, const ParamValue& value, const std::string& owner) {
  const SourceLocation nowhere{};
  auto check_real = [&](double v) {
    if (std::isinf(v)) fail_param(nowhere, owner, spec.name, "an infinite value", "give a finite number");
    check_range(spec, v, nowhere, owner, format_number(v));
  };
  if (const auto* v = std::get_if<std::int64_t>(&value)) check_range(spec, static_cast<double>(*v), nowhere, owner, std::to_string(*v));
  if (const auto* v = std::get_if<double>(&value)) check_real(*v);
  if (const auto* list = std::get_if<std::vector<double>>(&value)) {
    for (double v : *list) check_real(v);
  }
  if (const auto* text = std::get_if<std::string>(&value)) {
    if (!spec.choices.empty() && std::find(spec.choices.begin(), spec.choices.end(), *text) == spec.choices.end()) {
      fail_param(nowhere, owner, spec.name, "'" + *text + "' is not one of " + join(spec.choices),
                 "use one of " + join(spec.choices));
    }
  }
}

namespace {
ParamSpec make_spec(const std::string& name, ParamType type, std::optional<ParamValue> default_value) {
  ParamSpec spec;
  spec.name = name;
  spec.type = type;
  spec.default_value = std::move(default_value);
  return spec;
}
}  // namespace

// --- ParameterSchema --------------------------------------------------------------------------

ParamSpec& ParameterSchema::add(ParamSpec spec) {
  if (find(spec.name)) throw Error("ParameterSchema: parameter '" + spec.name + "' declared twice");
  specs_.push_back(std::move(spec));
  return specs_.back();
}

ParamSpec& ParameterSchema::boolean(const std::string& name, bool default_value) {
  return add(make_spec(name, ParamType::Bool, ParamValue{default_value}));
}
ParamSpec& ParameterSchema::integer(const std::string& name, std::int64_t default_value) {
  return add(make_spec(name, ParamType::Int, ParamValue{default_value}));
}
ParamSpec& ParameterSchema::real(const std::string& name, double default_value) {
  return add(make_spec(name, ParamType::Real, ParamValue{default_value}));
}
ParamSpec& ParameterSchema::text(const std::string& name, std::string default_value) {
  return add(make_spec(name, ParamType::String, ParamValue{std::move(default_value)}));
}
ParamSpec& ParameterSchema::real_list(const std::string& name, std::vector<double> default_value) {
  return add(make_spec(name, ParamType::RealList, ParamValue{std::move(default_value)}));
}
ParamSpec& ParameterSchema::required(const std::string& name, ParamType type) {
  return add(make_spec(name, type, std::nullopt));
}

const ParamSpec* ParameterSchema::find(const std::string& name) const {
  for (const auto& spec : specs_) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

// --- ParameterSet -----------------------------------------------------------------------------

const ParameterSet::Entry& ParameterSet::entry(const std::string& name) const {
  for (const auto& [key, e] : entries_) {
    if (key == name) return e;
  }
  throw Error((owner_.empty() ? std::string("parameters") : owner_) + ": no parameter '" + name +
              "' in the schema (a programming error: declare it in schema())");
}

namespace {
template <class T>
const T& typed(const ParamValue& value, const std::string& owner, const std::string& name, ParamType wanted) {
  if (const T* v = std::get_if<T>(&value)) return *v;
  throw Error(owner + ": parameter '" + name + "' is a " + param_type_name(type_of(value)) + ", read as " +
              param_type_name(wanted) + " (a programming error)");
}
}  // namespace

bool ParameterSet::get_bool(const std::string& name) const {
  return typed<bool>(entry(name).value, owner_, name, ParamType::Bool);
}
std::int64_t ParameterSet::get_int(const std::string& name) const {
  return typed<std::int64_t>(entry(name).value, owner_, name, ParamType::Int);
}
double ParameterSet::get_real(const std::string& name) const {
  return typed<double>(entry(name).value, owner_, name, ParamType::Real);
}
const std::string& ParameterSet::get_string(const std::string& name) const {
  return typed<std::string>(entry(name).value, owner_, name, ParamType::String);
}
const std::vector<double>& ParameterSet::get_real_list(const std::string& name) const {
  return typed<std::vector<double>>(entry(name).value, owner_, name, ParamType::RealList);
}

bool ParameterSet::was_given(const std::string& name) const { return entry(name).given; }

SourceLocation ParameterSet::location(const std::string& name) const {
  const Entry& e = entry(name);
  return e.given ? e.where : SourceLocation{"<default>", 0, 0};
}

void ParameterSet::fail(const std::string& name, const std::string& message) const {
  throw ConfigError(location(name).str() + ": " + owner_ + ": " + message);
}

nlohmann::json ParameterSet::to_json() const {
  nlohmann::json result = nlohmann::json::object();
  for (const auto& [name, e] : entries_) {
    std::visit([&, n = name](const auto& v) { result[n] = v; }, e.value);
  }
  return result;
}

void ParameterSet::set(const std::string& name, ParamValue value, SourceLocation where, bool given) {
  for (auto& [key, e] : entries_) {
    if (key == name) {
      e = Entry{std::move(value), std::move(where), given};
      return;
    }
  }
  entries_.emplace_back(name, Entry{std::move(value), std::move(where), given});
}

// --- binding ----------------------------------------------------------------------------------

ParameterSet bind_parameters(const ParameterSchema& schema, const ConfigNode& node, const std::string& owner,
                             const std::vector<std::string>& ignored_keys) {
  if (!node.is_null() && !node.is_map()) {
    throw ConfigError(node.location().str() + ": " + owner + ": a map of parameters expected, got " + got(node) +
                      " (write one `name: value` per line below the section)");
  }
  const auto ignored = [&](const std::string& key) {
    return std::find(ignored_keys.begin(), ignored_keys.end(), key) != ignored_keys.end();
  };

  std::vector<std::string> valid;
  for (const auto& spec : schema.specs()) valid.push_back(spec.name);
  for (const auto& key : node.keys()) {
    if (ignored(key) || schema.find(key)) continue;
    const std::string near = nearest_match(key, valid);
    const std::string fix = !near.empty()      ? "did you mean '" + near + "'?"
                            : valid.empty()    ? std::string("it takes no parameters; remove the key")
                                               : "valid parameters: " + join(valid);
    throw ConfigError(node.key_location(key).str() + ": " + owner + ": unknown parameter '" + key + "' (" + fix + ")");
  }

  ParameterSet result;
  result.set_owner(owner);
  for (const auto& spec : schema.specs()) {
    if (const ConfigNode* value = node.find(spec.name)) {
      result.set(spec.name, bind_value(spec, *value, owner), value->location(), true);
    } else if (spec.default_value) {
      result.set(spec.name, *spec.default_value, SourceLocation{"<default>", 0, 0}, false);
    } else {
      const SourceLocation where = node.location().file.empty() ? SourceLocation{"<config>", 0, 0} : node.location();
      throw ConfigError(where.str() + ": " + owner + ": missing required parameter '" + spec.name + "' (add `" +
                        spec.name + ": <" + param_type_name(spec.type) + ">`" +
                        (spec.doc.empty() ? "" : ": " + spec.doc) + ")");
    }
  }
  return result;
}

ParameterSet default_parameters(const ParameterSchema& schema, const std::string& owner) {
  return bind_parameters(schema, ConfigNode::null(SourceLocation{"<default>", 0, 0}), owner);
}

std::string nearest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = 0;
  for (const auto& candidate : candidates) {
    const std::size_t d = edit_distance(word, candidate);
    if (best.empty() || d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  // Reasonably close: at most a third of the longer word wrong (and at least one letter right).
  const std::size_t longer = std::max(word.size(), best.size());
  const std::size_t allowed = std::max<std::size_t>(1, longer / 3);
  if (best.empty() || best_distance > allowed || best_distance >= longer) return {};
  return best;
}

}  // namespace reconplan
