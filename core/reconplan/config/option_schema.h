#pragma once
// Each parameter declared once. An OptionSchema<Options> entry names a config key, binds it to a
// member of an options struct (a pointer to member, or a lambda returning a reference for a nested
// member), takes its default from that member's initialiser and carries the range or choices, the
// unit and the description. Binding a section, the range checks (of options read from a config and
// of options built in code) and docs/parameters.md all come from it:
//
//   struct TourOptions { int restarts = 8; Mode mode = Mode::Fast; };
//   const OptionSchema<TourOptions>& tour_options_schema() {
//     static const OptionSchema<TourOptions> schema = [] {
//       OptionSchema<TourOptions> s;
//       s.field("restarts", &TourOptions::restarts).range(1, 10000).describe("random restarts");
//       s.field("mode", &TourOptions::mode, {{"fast", Mode::Fast}, {"exact", Mode::Exact}}).describe("...");
//       s.rule("restarts", [](const TourOptions& o) { return o.restarts > 5000 && ... ? "why" : ""; });
//       return s;
//     }();
//     return schema;
//   }
//   const TourOptions options = tour_options_schema().read(params);  // params bound against .schema()
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "reconplan/config/parameters.h"
#include "reconplan/util/error.h"

namespace reconplan {

namespace detail {

// How a member type maps to a parameter type: bool, any integer, float or double, std::string or
// std::filesystem::path, std::vector<double>.
template <class T>
constexpr ParamType param_type_of() {
  if constexpr (std::is_same_v<T, bool>)
    return ParamType::Bool;
  else if constexpr (std::is_integral_v<T>)
    return ParamType::Int;
  else if constexpr (std::is_floating_point_v<T>)
    return ParamType::Real;
  else if constexpr (std::is_same_v<T, std::string> || std::is_same_v<T, std::filesystem::path>)
    return ParamType::String;
  else {
    static_assert(std::is_same_v<T, std::vector<double>>, "OptionSchema: unsupported member type");
    return ParamType::RealList;
  }
}

template <class T>
ParamValue to_param_value(const T& value) {
  if constexpr (std::is_same_v<T, bool>)
    return value;
  else if constexpr (std::is_integral_v<T>)
    return static_cast<std::int64_t>(value);
  else if constexpr (std::is_floating_point_v<T>)
    return static_cast<double>(value);
  else if constexpr (std::is_same_v<T, std::filesystem::path>)
    return value.string();
  else
    return value;
}

template <class T>
T from_param_value(const ParameterSet& params, const std::string& name) {
  if constexpr (std::is_same_v<T, bool>)
    return params.get_bool(name);
  else if constexpr (std::is_integral_v<T>)
    return static_cast<T>(params.get_int(name));
  else if constexpr (std::is_floating_point_v<T>)
    return static_cast<T>(params.get_real(name));
  else if constexpr (std::is_same_v<T, std::string>)
    return params.get_string(name);
  else if constexpr (std::is_same_v<T, std::filesystem::path>)
    return std::filesystem::path(params.get_string(name));
  else
    return params.get_real_list(name);
}

}  // namespace detail

template <class Options>
class OptionSchema {
 public:
  /// Fluent constraints of the entry just declared (valid until the next declaration).
  class Field {
   public:
    Field& min(double v) {
      spec_->min(v);
      return *this;
    }
    Field& max(double v) {
      spec_->max(v);
      return *this;
    }
    Field& range(double lo, double hi) {
      spec_->range(lo, hi);
      return *this;
    }
    Field& above(double v) {
      spec_->above(v);
      return *this;
    }
    Field& one_of(std::vector<std::string> values) {
      spec_->one_of(std::move(values));
      return *this;
    }
    Field& with_unit(std::string u) {
      spec_->with_unit(std::move(u));
      return *this;
    }
    Field& describe(std::string d) {
      spec_->describe(std::move(d));
      return *this;
    }
    /// The member keeps what earlier entries set unless the key is given (a preset's value that a
    /// key overrides); the documented default is the member's initialiser.
    Field& if_given() {
      *if_given_ = true;
      return *this;
    }

   private:
    friend class OptionSchema;
    Field(ParamSpec* spec, bool* if_given) : spec_(spec), if_given_(if_given) {}
    ParamSpec* spec_;
    bool* if_given_;
  };

  /// A member of Options: `&Options::threads`.
  template <class T>
  Field field(const std::string& name, T Options::*member) {
    return field(name, [member](Options& o) -> T& { return o.*member; });
  }

  /// A nested member: `[](EngineOptions& o) -> float& { return o.objective.h_max; }`.
  template <class Access, class = std::enable_if_t<std::is_invocable_v<Access, Options&>>>
  Field field(const std::string& name, Access access) {
    using T = std::remove_reference_t<std::invoke_result_t<Access, Options&>>;
    Options defaults{};
    ParamSpec& spec = add_spec(name, detail::param_type_of<T>(), detail::to_param_value(access(defaults)));
    if constexpr (std::is_unsigned_v<T> && !std::is_same_v<T, bool>) spec.min_value = 0.0;
    bindings_.push_back(Binding{[access, name](const ParameterSet& p, Options& o) {
                                  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
                                    // The parameter is an int64; a narrower member cannot hold every value.
                                    const std::int64_t v = p.get_int(name);
                                    if (!std::in_range<T>(v)) {
                                      p.fail(name, "parameter '" + name + "': " + std::to_string(v) +
                                                       " does not fit (use a value in [" +
                                                       std::to_string(std::numeric_limits<T>::min()) + ", " +
                                                       std::to_string(std::numeric_limits<T>::max()) + "])");
                                    }
                                  }
                                  access(o) = detail::from_param_value<T>(p, name);
                                },
                                [access](const Options& o) {
                                  Options copy = o;
                                  return std::optional<ParamValue>(detail::to_param_value(access(copy)));
                                },
                                false});
    return Field(&spec, &bindings_.back().if_given);
  }

  /// A member chosen by name (an enum): `{{"exact", Independence::Exact}, ...}`; the names are the
  /// choices and the default is the name of the member's initial value.
  template <class T>
  Field field(const std::string& name, T Options::*member, std::vector<std::pair<std::string, T>> names) {
    return field(
        name, [member](Options& o) -> T& { return o.*member; }, std::move(names));
  }
  template <class Access, class T, class = std::enable_if_t<std::is_invocable_v<Access, Options&>>>
  Field field(const std::string& name, Access access, std::vector<std::pair<std::string, T>> names) {
    Options defaults{};
    const T initial = access(defaults);
    std::string default_name;
    std::vector<std::string> choices;
    for (const auto& [text, value] : names) {
      choices.push_back(text);
      if (value == initial && default_name.empty()) default_name = text;
    }
    if (default_name.empty()) throw Error("OptionSchema: the default of '" + name + "' has no name");
    ParamSpec& spec = add_spec(name, ParamType::String, default_name);
    spec.choices = choices;
    bindings_.push_back(Binding{[access, name, names](const ParameterSet& p, Options& o) {
                                  const std::string& text = p.get_string(name);
                                  for (const auto& [n, value] : names)
                                    if (n == text) access(o) = value;
                                },
                                [access, names](const Options& o) {
                                  Options copy = o;
                                  for (const auto& [n, value] : names)
                                    if (value == access(copy)) return std::optional<ParamValue>(n);
                                  return std::optional<ParamValue>();
                                },
                                false});
    return Field(&spec, &bindings_.back().if_given);
  }

  /// A member of another type stored as a parameter type: `to(member)` gives the parameter value
  /// (bool, an integer, double, std::string or std::vector<double>), `from(value)` the member and
  /// may throw ConfigError, reported at the key (e.g. a list of three numbers for a Vec3d).
  template <class Access, class To, class From>
  Field converted(const std::string& name, Access access, To to, From from) {
    using T = std::remove_reference_t<std::invoke_result_t<Access, Options&>>;
    using Stored = std::decay_t<std::invoke_result_t<To, const T&>>;
    Options defaults{};
    ParamSpec& spec = add_spec(name, detail::param_type_of<Stored>(), detail::to_param_value(to(access(defaults))));
    bindings_.push_back(Binding{[access, from, name](const ParameterSet& p, Options& o) {
                                  try {
                                    access(o) = from(detail::from_param_value<Stored>(p, name));
                                  } catch (const ConfigError& e) {
                                    p.fail(name, e.what());
                                  }
                                },
                                [access, to](const Options& o) {
                                  Options copy = o;
                                  return std::optional<ParamValue>(detail::to_param_value(to(access(copy))));
                                },
                                false});
    return Field(&spec, &bindings_.back().if_given);
  }

  /// A member set from a name through `from_name` (a preset): the choices are declared with
  /// one_of, the default is `default_name`. Not checked by check() (any value may be built in code).
  template <class Access, class FromName>
  Field preset(const std::string& name, Access access, std::string default_name, FromName from_name) {
    ParamSpec& spec = add_spec(name, ParamType::String, std::move(default_name));
    bindings_.push_back(Binding{[access, from_name, name](const ParameterSet& p, Options& o) {
                                  access(o) = from_name(p.get_string(name));
                                },
                                [](const Options&) { return std::optional<ParamValue>(); }, false});
    return Field(&spec, &bindings_.back().if_given);
  }

  /// The entries and rules of a base struct's schema (keys several option structs share).
  template <class Base>
  void include(const OptionSchema<Base>& base) {
    static_assert(std::is_base_of_v<Base, Options>, "OptionSchema::include: not a base of the options");
    for (std::size_t i = 0; i < base.bindings_.size(); ++i) {
      const auto& b = base.bindings_[i];
      schema_.append(base.schema_.specs()[i]);
      bindings_.push_back(
          Binding{[read = b.read](const ParameterSet& p, Options& o) { read(p, static_cast<Base&>(o)); },
                  [value = b.value](const Options& o) { return value(static_cast<const Base&>(o)); }, b.if_given});
    }
    for (const auto& r : base.rules_) {
      rules_.push_back(Rule{r.key, [v = r.violation](const Options& o) { return v(static_cast<const Base&>(o)); }});
    }
  }

  /// A rule between members the ranges cannot express: `violation` returns why the options break
  /// it, or an empty string. Reported at the location of `key`.
  void rule(std::string key, std::function<std::string(const Options&)> violation) {
    rules_.push_back(Rule{std::move(key), std::move(violation)});
  }

  const ParameterSchema& schema() const { return schema_; }

  /// Sets every member from parameters bound against schema() and applies the rules.
  void read_into(const ParameterSet& params, Options& options) const {
    const auto& specs = schema_.specs();
    for (std::size_t i = 0; i < bindings_.size(); ++i) {
      if (bindings_[i].if_given && !params.was_given(specs[i].name)) continue;
      bindings_[i].read(params, options);
    }
    for (const Rule& r : rules_) {
      const std::string why = r.violation(options);
      if (!why.empty()) params.fail(r.key, why);
    }
  }
  Options read(const ParameterSet& params) const {
    Options options{};
    read_into(params, options);
    return options;
  }
  /// Binds a config section (null: all defaults); errors carry file:line:column.
  Options bind(const ConfigNode& section, const std::string& owner,
               const std::vector<std::string>& ignored_keys = {}) const {
    return read(bind_parameters(schema_, section, owner, ignored_keys));
  }

  /// Checks options built in code against the ranges, choices and rules; throws ConfigError
  /// "<owner>: parameter '<name>': ...".
  void check(const Options& options, const std::string& owner) const {
    const auto& specs = schema_.specs();
    for (std::size_t i = 0; i < bindings_.size(); ++i) {
      if (const auto value = bindings_[i].value(options)) check_parameter_value(specs[i], *value, owner);
    }
    for (const Rule& r : rules_) {
      const std::string why = r.violation(options);
      if (!why.empty()) throw ConfigError(owner + ": " + why);
    }
  }

 private:
  template <class Other>
  friend class OptionSchema;
  struct Binding {
    std::function<void(const ParameterSet&, Options&)> read;
    std::function<std::optional<ParamValue>(const Options&)> value;  ///< none: not checked
    bool if_given = false;
  };
  struct Rule {
    std::string key;
    std::function<std::string(const Options&)> violation;
  };

  ParamSpec& add_spec(const std::string& name, ParamType type, ParamValue default_value) {
    switch (type) {
      case ParamType::Bool: return schema_.boolean(name, std::get<bool>(default_value));
      case ParamType::Int: return schema_.integer(name, std::get<std::int64_t>(default_value));
      case ParamType::Real: return schema_.real(name, std::get<double>(default_value));
      case ParamType::String: return schema_.text(name, std::get<std::string>(default_value));
      case ParamType::RealList: return schema_.real_list(name, std::get<std::vector<double>>(default_value));
    }
    throw Error("OptionSchema: unknown parameter type");
  }

  ParameterSchema schema_;
  std::vector<Binding> bindings_;  ///< one per schema entry, same order
  std::vector<Rule> rules_;
};

}  // namespace reconplan
