#include "reconplan/config/config_node.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "reconplan/config/scalar_parse.h"
#include "reconplan/util/error.h"

namespace reconplan {

// The bytes of configs/default.yaml, generated at build time (see the embed block in
// core/CMakeLists.txt).
namespace detail {
extern const unsigned char kEmbeddedDefaultConfig[];
}

namespace {

const char* kind_description(ConfigNode::Kind kind) {
  switch (kind) {
    case ConfigNode::Kind::Null: return "nothing";
    case ConfigNode::Kind::Scalar: return "a single value";
    case ConfigNode::Kind::Sequence: return "a list";
    case ConfigNode::Kind::Map: return "a map";
  }
  return "?";
}

std::string got(const ConfigNode& node) {
  if (node.is_scalar()) return "'" + node.text() + "'";
  return kind_description(node.kind());
}

[[noreturn]] void fail_at(const SourceLocation& where, const std::string& message) {
  throw ConfigError(where.str() + ": " + message);
}

SourceLocation location_of(const YAML::Mark& mark, const std::string& source) {
  if (mark.is_null() || mark.line < 0) return SourceLocation{source, 0, 0};
  return SourceLocation{source, mark.line + 1, mark.column + 1};
}

// Limits of a config document. yaml-cpp keeps an alias (*a) as a reference to its anchor, so a
// "billion laughs" document is small to parse but exponential to convert; real configs have a
// few hundred nodes and a nesting depth below 10.
constexpr std::size_t kMaxConfigNodes = 100000;
constexpr int kMaxConfigDepth = 64;

struct ConversionBudget {
  std::size_t nodes = 0;
  std::string_view text;  ///< the document, for the quote check below
};

// yaml-cpp 0.7 accepts a quoted scalar whose closing quote is missing when a newline follows
// (`name: "abc` at the end of a file reads as "abc "), so the rest of the file silently becomes
// text. Checks, from the opening quote at `offset`, that the scalar is closed.
bool quote_is_closed(std::string_view text, std::size_t offset) {
  if (offset >= text.size()) return true;  // no source position: nothing to check
  const char quote = text[offset];
  if (quote != '"' && quote != '\'') return true;  // a block scalar (| or >)
  for (std::size_t i = offset + 1; i < text.size(); ++i) {
    if (quote == '"' && text[i] == '\\') {
      ++i;  // an escape: the next character never closes
    } else if (text[i] == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;  // '' inside single quotes is one quote
      } else {
        return true;
      }
    }
  }
  return false;
}

ConfigNode convert(const YAML::Node& node, const std::string& source, ConversionBudget& budget, int depth = 0) {
  const SourceLocation where = location_of(node.Mark(), source);
  if (++budget.nodes > kMaxConfigNodes) {
    fail_at(where, "config: more than " + std::to_string(kMaxConfigNodes) +
                       " values (aliases expanding into each other?); a reconplan config is much smaller");
  }
  if (depth > kMaxConfigDepth) {
    fail_at(where, "config: nested deeper than " + std::to_string(kMaxConfigDepth) + " levels");
  }
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      return ConfigNode::null(where);
    case YAML::NodeType::Scalar:
      // yaml-cpp tags plain scalars "?" and quoted or block scalars "!".
      if (node.Tag() != "!") return ConfigNode::scalar(node.Scalar(), where);
      if (node.Mark().pos >= 0 && !quote_is_closed(budget.text, static_cast<std::size_t>(node.Mark().pos))) {
        fail_at(where, "YAML syntax error: the quote opened here is never closed (add the closing quote)");
      }
      return ConfigNode::quoted_scalar(node.Scalar(), where);
    case YAML::NodeType::Sequence: {
      std::vector<ConfigNode> items;
      for (const auto& item : node) items.push_back(convert(item, source, budget, depth + 1));
      return ConfigNode::sequence(std::move(items), where);
    }
    case YAML::NodeType::Map: {
      ConfigNode map = ConfigNode::map(where);
      for (const auto& entry : node) {
        const SourceLocation key_where = location_of(entry.first.Mark(), source);
        if (!entry.first.IsScalar()) {
          fail_at(key_where, "config: map keys must be plain names (write `name: value`)");
        }
        const std::string key = entry.first.Scalar();
        if (map.has(key)) {
          fail_at(key_where, "config: duplicate key '" + key + "', first given at " +
                                 map.key_location(key).str() + " (remove one of them)");
        }
        ConfigNode value = convert(entry.second, source, budget, depth + 1);
        // yaml-cpp places an empty value (`key:`) at the start of the next line: point at the key.
        if (value.is_null()) value = ConfigNode::null(key_where);
        map.set(key, std::move(value), key_where);
      }
      return map;
    }
  }
  return ConfigNode();
}

ConfigNode parse_text(const std::string& text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    fail_at(location_of(e.mark, source_name),
            "YAML syntax error: " + e.msg + " (check indentation, colons and quotes)");
  } catch (const YAML::Exception& e) {
    fail_at(location_of(e.mark, source_name), std::string("YAML error: ") + e.what());
  }
  ConversionBudget budget;
  budget.text = text;
  return convert(root, source_name, budget);
}

// Appends `node` to the emitter; quoted scalars stay quoted so that they read back as strings.
void emit(YAML::Emitter& out, const ConfigNode& node) {
  switch (node.kind()) {
    case ConfigNode::Kind::Null: out << YAML::Null; break;
    case ConfigNode::Kind::Scalar:
      if (node.is_quoted()) out << YAML::DoubleQuoted << node.text();
      else out << node.text();
      break;
    case ConfigNode::Kind::Sequence: {
      bool all_scalars = true;
      for (const auto& item : node.items()) all_scalars = all_scalars && item.is_scalar();
      if (all_scalars) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const auto& item : node.items()) emit(out, item);
      out << YAML::EndSeq;
      break;
    }
    case ConfigNode::Kind::Map:
      if (node.keys().empty()) out << YAML::Flow;
      out << YAML::BeginMap;
      for (const auto& key : node.keys()) {
        out << YAML::Key << key << YAML::Value;
        emit(out, node.at(key));
      }
      out << YAML::EndMap;
      break;
  }
}

const std::string kEmbeddedSource = "<embedded default.yaml>";

const ConfigNode& embedded_default() {
  static const ConfigNode parsed = [] {
    ConfigNode root = parse_text(reinterpret_cast<const char*>(detail::kEmbeddedDefaultConfig), kEmbeddedSource);
    if (!root.is_map()) throw Error("the embedded default config is not a map (rebuild reconplan)");
    return root;
  }();
  return parsed;
}

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw ConfigError(path.string() + ": config: file not found (check the path; relative paths "
                      "are relative to the working directory, base: paths to the including file)");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path.string() + ": config: is a directory, not a YAML file (name a .yaml file)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": config: cannot open the file (check its permissions)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Loads `file` and, recursively, its bases. `chain` holds the files being loaded (cycle check).
ConfigNode load_with_bases(const std::filesystem::path& file, std::vector<std::filesystem::path>& chain,
                           const SourceLocation& included_from) {
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(std::filesystem::absolute(file), ec);
  for (const auto& loading : chain) {
    if (loading == canonical) {
      std::string loop;
      for (const auto& f : chain) loop += f.filename().string() + " -> ";
      loop += canonical.filename().string();
      fail_at(included_from, "config: base cycle " + loop + " (remove the base: that closes the loop)");
    }
  }
  if (included_from.line > 0 && !std::filesystem::exists(file, ec)) {
    fail_at(included_from, "config: base file '" + file.string() + "' not found (base: paths are relative "
                           "to the including file)");
  }
  ConfigNode node = parse_yaml_file(file);
  if (node.is_null()) node = ConfigNode::map(SourceLocation{file.string(), 1, 1});
  if (!node.is_map()) {
    fail_at(node.location(), "config: the top level must be a map of sections (section: ...), got " + got(node));
  }

  ConfigNode result;
  if (const ConfigNode* base = node.find("base")) {
    if (!base->is_scalar() || base->text().empty()) {
      fail_at(base->location(), "config: base must be the file name of another config, got " + got(*base) +
                                    " (write `base: other.yaml`)");
    }
    const std::filesystem::path base_path = file.parent_path() / base->text();
    if (base->text() == "default.yaml" && !std::filesystem::exists(base_path, ec)) {
      result = embedded_default();
    } else {
      chain.push_back(canonical);
      result = load_with_bases(base_path, chain, base->location());
      chain.pop_back();
    }
    node.erase("base");
  } else {
    result = embedded_default();
  }
  merge_config(result, node);
  return result;
}

// Gives every node of a --set value the location "--set".
void relocate(ConfigNode& node, const SourceLocation& where) {
  switch (node.kind()) {
    case ConfigNode::Kind::Null: node = ConfigNode::null(where); break;
    case ConfigNode::Kind::Scalar:
      node = node.is_quoted() ? ConfigNode::quoted_scalar(node.text(), where) : ConfigNode::scalar(node.text(), where);
      break;
    case ConfigNode::Kind::Sequence: {
      std::vector<ConfigNode> items = node.items();
      for (auto& item : items) relocate(item, where);
      node = ConfigNode::sequence(std::move(items), where);
      break;
    }
    case ConfigNode::Kind::Map: {
      ConfigNode map = ConfigNode::map(where);
      for (const auto& key : node.keys()) {
        ConfigNode value = node.at(key);
        relocate(value, where);
        map.set(key, std::move(value), where);
      }
      node = std::move(map);
      break;
    }
  }
}

std::vector<std::string> split_key_path(const std::string& override_text, const std::string& path) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(path);
  while (std::getline(in, part, '.')) parts.push_back(part);
  if (path.empty() || path.back() == '.') parts.push_back("");
  for (const auto& p : parts) {
    if (p.empty()) {
      throw ConfigError("--set: '" + override_text + "': empty key in '" + path +
                        "' (write section.key=value, e.g. --set optimizer.max_iterations=100)");
    }
  }
  return parts;
}

}  // namespace

// --- ConfigNode -------------------------------------------------------------------------------

ConfigNode ConfigNode::scalar(std::string value, SourceLocation where) {
  ConfigNode node;
  node.kind_ = Kind::Scalar;
  node.text_ = std::move(value);
  node.where_ = std::move(where);
  return node;
}

ConfigNode ConfigNode::quoted_scalar(std::string value, SourceLocation where) {
  ConfigNode node = scalar(std::move(value), std::move(where));
  node.quoted_ = true;
  return node;
}

ConfigNode ConfigNode::null(SourceLocation where) {
  ConfigNode node;
  node.where_ = std::move(where);
  return node;
}

ConfigNode ConfigNode::sequence(std::vector<ConfigNode> items, SourceLocation where) {
  ConfigNode node;
  node.kind_ = Kind::Sequence;
  node.items_ = std::move(items);
  node.where_ = std::move(where);
  return node;
}

ConfigNode ConfigNode::map(SourceLocation where) {
  ConfigNode node;
  node.kind_ = Kind::Map;
  node.where_ = std::move(where);
  return node;
}

const std::string& ConfigNode::text() const {
  if (kind_ != Kind::Scalar) fail_at(where_, "a single value expected, got " + std::string(kind_description(kind_)));
  return text_;
}

double ConfigNode::as_double() const {
  const auto value = kind_ == Kind::Scalar && !quoted_ ? detail::parse_real(text_) : std::nullopt;
  if (!value) fail_at(where_, "number expected, got " + got(*this));
  return *value;
}

std::int64_t ConfigNode::as_int() const {
  const auto value = kind_ == Kind::Scalar && !quoted_ ? detail::parse_int(text_) : std::nullopt;
  if (!value) fail_at(where_, "integer expected, got " + got(*this));
  return *value;
}

bool ConfigNode::as_bool() const {
  const auto value = kind_ == Kind::Scalar && !quoted_ ? detail::parse_bool(text_) : std::nullopt;
  if (!value) fail_at(where_, "true or false expected, got " + got(*this));
  return *value;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> result;
  result.reserve(entries_.size());
  for (const auto& [key, value] : entries_) result.push_back(key);
  return result;
}

bool ConfigNode::has(std::string_view key) const { return find(key) != nullptr; }

const ConfigNode* ConfigNode::find(std::string_view key) const {
  for (const auto& [k, value] : entries_) {
    if (k == key) return &value;
  }
  return nullptr;
}

const ConfigNode& ConfigNode::at(std::string_view key) const {
  if (kind_ != Kind::Map) fail_at(where_, "a map expected, got " + got(*this));
  const ConfigNode* node = find(key);
  if (!node) fail_at(where_, "missing key '" + std::string(key) + "'");
  return *node;
}

SourceLocation ConfigNode::key_location(std::string_view key) const {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].first == key) return key_locations_[i];
  }
  return where_;
}

void ConfigNode::set(const std::string& key, ConfigNode value) {
  SourceLocation key_where = value.location();
  set(key, std::move(value), std::move(key_where));
}

void ConfigNode::set(const std::string& key, ConfigNode value, SourceLocation key_where) {
  if (kind_ == Kind::Null) kind_ = Kind::Map;
  if (kind_ != Kind::Map) throw Error("ConfigNode::set('" + key + "') on " + kind_description(kind_));
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].first == key) {
      entries_[i].second = std::move(value);
      key_locations_[i] = std::move(key_where);
      return;
    }
  }
  entries_.emplace_back(key, std::move(value));
  key_locations_.push_back(std::move(key_where));
}

void ConfigNode::erase(std::string_view key) {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].first == key) {
      entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(i));
      key_locations_.erase(key_locations_.begin() + static_cast<std::ptrdiff_t>(i));
      return;
    }
  }
}

nlohmann::json ConfigNode::to_json() const {
  switch (kind_) {
    case Kind::Null: return nullptr;
    case Kind::Scalar: {
      if (quoted_) return text_;
      if (text_ == "true" || text_ == "false") return text_ == "true";
      if (const auto i = detail::parse_int(text_)) return *i;
      if (const auto d = detail::parse_real(text_); d && std::isfinite(*d)) return *d;
      return text_;
    }
    case Kind::Sequence: {
      nlohmann::json array = nlohmann::json::array();
      for (const auto& item : items_) array.push_back(item.to_json());
      return array;
    }
    case Kind::Map: {
      // ordered_json would keep the file order, but json is the interface type: keys are sorted.
      nlohmann::json object = nlohmann::json::object();
      for (const auto& [key, value] : entries_) object[key] = value.to_json();
      return object;
    }
  }
  return nullptr;
}

std::string ConfigNode::to_yaml() const {
  YAML::Emitter out;
  out.SetIndent(2);
  emit(out, *this);
  std::string text = out.c_str();
  if (text.empty() || text.back() != '\n') text += '\n';
  return text;
}

// --- parsing and loading ----------------------------------------------------------------------

ConfigNode parse_yaml_file(const std::filesystem::path& path) {
  return parse_text(read_file(path), path.string());
}

ConfigNode parse_yaml_string(const std::string& text, const std::string& source_name) {
  return parse_text(text, source_name);
}

void merge_config(ConfigNode& base, const ConfigNode& overlay) {
  if (base.is_map() && overlay.is_map()) {
    const ConfigNode* base_plugin = base.find("plugin");
    const ConfigNode* overlay_plugin = overlay.find("plugin");
    if (base_plugin && overlay_plugin && base_plugin->is_scalar() && overlay_plugin->is_scalar() &&
        base_plugin->text() != overlay_plugin->text()) {
      base = overlay;  // another plugin: the old plugin's parameters do not apply
      return;
    }
    for (const auto& key : overlay.keys()) {
      const ConfigNode& value = overlay.at(key);
      if (const ConfigNode* existing = base.find(key)) {
        ConfigNode merged = *existing;
        merge_config(merged, value);
        base.set(key, std::move(merged), overlay.key_location(key));
      } else {
        base.set(key, value, overlay.key_location(key));
      }
    }
    return;
  }
  if (base.is_scalar() && !base.is_quoted() && overlay.is_map() && !overlay.has("plugin") &&
      !overlay.keys().empty()) {
    // `optimizer: simplex` refined by `optimizer: {max_iterations: 10}`: keep the plugin name.
    ConfigNode expanded = ConfigNode::map(overlay.location());
    expanded.set("plugin", base);
    merge_config(expanded, overlay);
    base = std::move(expanded);
    return;
  }
  base = overlay;
}

ConfigNode load_config(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  std::vector<std::filesystem::path> chain;
  ConfigNode root = load_with_bases(path, chain, SourceLocation{path.string(), 0, 0});
  apply_overrides(root, overrides);
  return root;
}

ConfigNode default_config(const std::vector<std::string>& overrides) {
  ConfigNode root = embedded_default();
  apply_overrides(root, overrides);
  return root;
}

void apply_overrides(ConfigNode& root, const std::vector<std::string>& overrides) {
  const SourceLocation where{"--set", 0, 0};
  for (const auto& text : overrides) {
    const auto eq = text.find('=');
    if (eq == std::string::npos) {
      throw ConfigError("--set: '" + text + "': expected key=value (e.g. --set optimizer.max_iterations=100)");
    }
    const std::vector<std::string> path = split_key_path(text, text.substr(0, eq));
    if (path.size() == 1 && path[0] == "base") {
      throw ConfigError("--set: '" + text + "': base cannot be overridden (name the base in the config file)");
    }
    ConfigNode value;
    try {
      value = parse_yaml_string(text.substr(eq + 1), "--set");
    } catch (const ConfigError& e) {
      throw ConfigError("--set: '" + text + "': the value is not valid YAML: " + e.what() +
                        " (quote it: --set 'key=\"text\"')");
    }
    relocate(value, where);

    // Lists are replaced as a whole; a key path cannot descend into one.
    const ConfigNode* node = &root;
    for (std::size_t i = 0; i + 1 < path.size() && node; ++i) {
      node = node->is_map() ? node->find(path[i]) : nullptr;
      if (node && node->is_sequence()) {
        throw ConfigError("--set: '" + text + "': '" + path[i] + "' is a list (set it as a whole, e.g. --set " +
                          path[i] + "=[a, b])");
      }
    }

    ConfigNode overlay = std::move(value);
    for (std::size_t i = path.size(); i-- > 0;) {
      ConfigNode level = ConfigNode::map(where);
      level.set(path[i], std::move(overlay), where);
      overlay = std::move(level);
    }
    merge_config(root, overlay);
  }
}

void write_resolved_config(const ConfigNode& root, const std::filesystem::path& file, const std::string& origin) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw InputError(file.string() + ": cannot write the resolved config (check that the output directory "
                     "exists and is writable)");
  }
  out << "# Fully resolved reconplan configuration";
  if (!origin.empty()) out << " (" << origin << ")";
  out << ".\n# Every default is spelled out; `reconplan plan -c " << file.filename().string()
      << "` reproduces the run.\n";
  out << root.to_yaml();
  out.close();  // a small file reaches the disk only here: a full disk shows now or never
  if (!out) throw Error(file.string() + ": writing the resolved config failed (disk full?)");
}

}  // namespace reconplan
