#include "reconplan/plugin/plugin_registry.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <set>
#include <sstream>

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include "reconplan/util/error.h"

namespace reconplan {

namespace {

// A loaded plugin library and its manifest; the manifest lives inside the library, so the two
// are kept together and the library is unloaded only when nothing refers to either.
struct LoadedLibrary {
  boost::dll::shared_library library;
  const PluginManifest* manifest = nullptr;
};

constexpr const char* kFilePrefix = "reconplan_";
constexpr const char* kFileSuffix = ".so";
constexpr PluginKind kAllKinds[] = {PluginKind::Heuristic, PluginKind::Backend, PluginKind::Optimizer,
                                    PluginKind::Tour};

std::string join(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string result;
  for (std::size_t i = 0; i < items.size(); ++i) result += (i ? separator : "") + items[i];
  return result;
}

std::string join_paths(const std::vector<std::filesystem::path>& paths) {
  std::vector<std::string> texts;
  for (const auto& p : paths) texts.push_back(p.string());
  return texts.empty() ? std::string("nothing") : join(texts);
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_plugin_file_name(const std::string& file_name) {
  return file_name.rfind(kFilePrefix, 0) == 0 && ends_with(file_name, kFileSuffix);
}

bool is_valid_plugin_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

[[noreturn]] void fail(const std::filesystem::path& library, const std::string& what, const std::string& fix) {
  throw PluginError(library.string() + ": " + what + " (" + fix + ")");
}

}  // namespace

// Loads and checks one library: the entry point first, then the ABI version (the first member,
// readable whatever the rest of the layout), then the kind, and only then name, schema and factory.
static std::pair<PluginInfo, std::shared_ptr<void>> load_plugin_library(const std::filesystem::path& path) {
  auto loaded = std::make_shared<LoadedLibrary>();
  // rtld_now: unresolved symbols fail here, with the loader's message, not at a later call.
  boost::dll::fs::error_code ec;
  loaded->library.load(path, ec, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  if (ec) {
    const char* loader_message = ::dlerror();  // Boost.DLL's error code alone does not say why
    fail(path, std::string("the library fails to load: ") + (loader_message ? loader_message : ec.message()),
         "rebuild it against this reconplan and check its dependencies with: ldd " + path.string());
  }
  if (!loaded->library.has(kPluginEntrySymbol)) {
    fail(path, std::string("missing entry point '") + kPluginEntrySymbol + "'",
         "end the plugin's main file with RECONPLAN_EXPORT_PLUGIN(...)");
  }
  const PluginManifest* manifest = loaded->library.get<PluginEntryFunction>(kPluginEntrySymbol)();
  if (!manifest) fail(path, "the entry point returned no manifest", "use RECONPLAN_EXPORT_PLUGIN(...)");
  if (manifest->abi_version != kPluginAbiVersion) {
    fail(path, "ABI version " + std::to_string(manifest->abi_version) + ", expected " +
                   std::to_string(kPluginAbiVersion),
         "rebuild the plugin against this version of reconplan");
  }
  const std::string kind_text = manifest->kind ? manifest->kind : "";
  PluginKind kind{};
  try {
    kind = plugin_kind_from_name(kind_text);
  } catch (const PluginError&) {
    fail(path, "unknown kind '" + kind_text + "'",
         "a plugin implements one of heuristic, backend, optimizer, tour; use RECONPLAN_EXPORT_PLUGIN(...)");
  }
  const std::string name = manifest->name ? manifest->name : "";
  if (!is_valid_plugin_name(name)) {
    fail(path, "invalid plugin name '" + name + "'", "use lower-case letters, digits and '_'");
  }
  const std::string file_name = path.filename().string();
  if (is_plugin_file_name(file_name)) {
    const std::string expected = std::string(kFilePrefix) + plugin_kind_name(kind) + "_" + name + kFileSuffix;
    if (file_name != expected) {
      fail(path, std::string("the file name does not match the plugin's kind and name (") + plugin_kind_name(kind) +
                     " '" + name + "')",
           "name the library " + expected + ", as reconplan_add_plugin(KIND " + plugin_kind_name(kind) + " NAME " +
               name + ") does");
    }
  }
  if (!manifest->schema || !manifest->create) {
    fail(path, "the manifest has no schema or factory function", "use RECONPLAN_EXPORT_PLUGIN(...)");
  }
  loaded->manifest = manifest;

  PluginInfo info{kind, name, manifest->summary ? manifest->summary : "", path, {}};
  try {
    info.schema = manifest->schema();
  } catch (const std::exception& e) {
    fail(path, std::string("schema() threw: ") + e.what(), "fix the plugin's schema() function");
  } catch (...) {
    fail(path, "schema() threw an exception that is not a std::exception", "fix the plugin's schema() function");
  }
  return {std::move(info), std::static_pointer_cast<void>(loaded)};
}

PluginInfo inspect_plugin_library(const std::filesystem::path& library) {
  return load_plugin_library(library).first;
}

std::filesystem::path default_plugin_directory() {
  std::error_code ec;
  const std::filesystem::path core_library = boost::dll::this_line_location(ec);
  if (ec || core_library.empty()) return {};
  return (core_library.parent_path() / "reconplan" / "plugins").lexically_normal();
}

std::vector<std::filesystem::path> plugin_search_paths(const ConfigNode& config) {
  const ConfigNode* section = config.find("plugins");
  if (!section || section->is_null()) return {};
  if (!section->is_map()) {
    throw ConfigError(section->location().str() + ": plugins: a map expected (write `plugins:` and below it " +
                      "`paths: [dir, ...]`)");
  }
  for (const auto& key : section->keys()) {
    if (key != "paths") {
      const std::string near = nearest_match(key, {"paths"});
      throw ConfigError(section->key_location(key).str() + ": plugins: unknown key '" + key + "' (" +
                        (near.empty() ? std::string("the only key is 'paths'") : "did you mean 'paths'?") + ")");
    }
  }
  const ConfigNode* paths = section->find("paths");
  std::vector<const ConfigNode*> entries;
  if (!paths || paths->is_null()) return {};
  if (paths->is_scalar()) entries.push_back(paths);
  else if (paths->is_sequence()) for (const auto& item : paths->items()) entries.push_back(&item);
  else throw ConfigError(paths->location().str() + ": plugins: paths must be a list of directories (write " +
                         "`paths: [dir, ...]`)");

  std::vector<std::filesystem::path> result;
  for (const ConfigNode* entry : entries) {
    if (!entry->is_scalar() || entry->text().empty()) {
      throw ConfigError(entry->location().str() + ": plugins: each entry of paths must be a directory name");
    }
    std::filesystem::path p = entry->text();
    // Relative to the config file that set it, where that is a file (not --set or a default).
    const std::filesystem::path origin = entry->location().file;
    std::error_code ec;
    if (p.is_relative() && entry->location().line > 0 && std::filesystem::is_regular_file(origin, ec)) {
      p = origin.parent_path() / p;
    }
    result.push_back(p.lexically_normal());
  }
  return result;
}

PluginRegistry PluginRegistry::discover(const std::vector<std::filesystem::path>& extra_paths) {
  struct Candidate {
    std::filesystem::path path;
    std::string origin;  // for messages about missing paths
  };
  std::vector<Candidate> candidates;
  for (const auto& p : extra_paths) candidates.push_back({p, "the config's plugins.paths"});
  if (const char* env = std::getenv("RECONPLAN_PLUGIN_PATH")) {
    std::istringstream in(env);
    std::string part;
    while (std::getline(in, part, ':')) {
      if (!part.empty()) candidates.push_back({part, "RECONPLAN_PLUGIN_PATH"});
    }
  }
  candidates.push_back({default_plugin_directory(), "the build or install tree"});

  PluginRegistry registry;
  std::set<std::filesystem::path> seen_dirs;
  std::vector<std::filesystem::path> files;
  for (const auto& candidate : candidates) {
    if (candidate.path.empty()) continue;
    std::error_code ec;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(candidate.path, ec);
    if (!seen_dirs.insert(ec ? candidate.path : canonical).second) continue;
    registry.searched_.push_back(candidate.path);
    if (std::filesystem::is_regular_file(candidate.path, ec)) {
      files.push_back(candidate.path);
      continue;
    }
    if (!std::filesystem::is_directory(candidate.path, ec)) {
      registry.problems_.push_back(candidate.path.string() + ": plugin path from " + candidate.origin +
                                   " does not exist or is not a directory");
      continue;
    }
    std::vector<std::filesystem::path> in_dir;
    for (const auto& entry : std::filesystem::directory_iterator(candidate.path, ec)) {
      const std::string file_name = entry.path().filename().string();
      if (is_plugin_file_name(file_name) && entry.is_regular_file(ec)) in_dir.push_back(entry.path());
    }
    if (ec) registry.problems_.push_back(candidate.path.string() + ": cannot list the directory: " + ec.message());
    std::sort(in_dir.begin(), in_dir.end());
    files.insert(files.end(), in_dir.begin(), in_dir.end());
  }

  std::vector<PluginInfo> found;
  std::vector<std::shared_ptr<void>> libraries;
  for (const auto& file : files) {
    try {
      auto [info, library] = load_plugin_library(file);
      const auto duplicate = std::find_if(found.begin(), found.end(), [&](const PluginInfo& other) {
        return other.kind == info.kind && other.name == info.name;
      });
      if (duplicate != found.end()) {
        // Earlier search paths win, so a config or RECONPLAN_PLUGIN_PATH can replace a built-in plugin.
        registry.problems_.push_back(file.string() + ": " + plugin_kind_name(info.kind) + " '" + info.name +
                                     "' ignored, already found in " + duplicate->library.string());
        continue;
      }
      found.push_back(std::move(info));
      libraries.push_back(std::move(library));
    } catch (const PluginError& e) {
      registry.problems_.push_back(e.what());
    }
  }

  std::vector<std::size_t> order(found.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::pair(static_cast<int>(found[a].kind), found[a].name) <
           std::pair(static_cast<int>(found[b].kind), found[b].name);
  });
  for (std::size_t i : order) {
    registry.plugins_.push_back(std::move(found[i]));
    registry.libraries_.push_back(std::move(libraries[i]));
  }
  return registry;
}

std::vector<std::string> PluginRegistry::names(PluginKind kind) const {
  std::vector<std::string> result;
  for (const auto& info : plugins_) {
    if (info.kind == kind) result.push_back(info.name);
  }
  return result;
}

const PluginInfo* PluginRegistry::find(PluginKind kind, const std::string& name) const {
  for (const auto& info : plugins_) {
    if (info.kind == kind && info.name == name) return &info;
  }
  return nullptr;
}

const PluginInfo& PluginRegistry::get(PluginKind kind, const std::string& name) const {
  if (const PluginInfo* info = find(kind, name)) return *info;
  // The library that should provide it was found but failed to load: that is the error to show.
  const std::string expected_file = std::string(kFilePrefix) + plugin_kind_name(kind) + "_" + name + kFileSuffix;
  for (const std::string& problem : problems_) {
    if (problem.find(expected_file) != std::string::npos) {
      throw PluginError(std::string(plugin_kind_name(kind)) + " plugin '" + name + "' is not available: " + problem);
    }
  }
  const std::vector<std::string> available = names(kind);
  const std::string near = nearest_match(name, available);
  std::string message = std::string("unknown ") + plugin_kind_name(kind) + " plugin '" + name + "' (";
  if (!near.empty()) message += "did you mean '" + near + "'? ";
  message += available.empty() ? std::string("no ") + plugin_kind_name(kind) + " plugins were found"
                               : std::string("available: ") + join(available);
  message += "; searched: " + join_paths(searched_);
  // A library that failed to load may be the one meant to provide it (libfoo.so in plugins.paths):
  // say which failed and why, not only how many.
  for (std::size_t i = 0; i < problems_.size() && i < 3; ++i) message += "; " + problems_[i];
  if (problems_.size() > 3) message += "; and " + std::to_string(problems_.size() - 3) + " more, see `reconplan plugins`";
  message += ")";
  throw PluginError(message);
}

std::string plugin_label(const ConfigNode& section_node, const std::string& section) {
  const ConfigNode* name = section_node.is_map() ? section_node.find("plugin") : &section_node;
  return name && name->is_scalar() ? section + " '" + name->text() + "'" : section;
}

std::shared_ptr<void> PluginRegistry::library_handle(PluginKind kind, const std::string& name) const {
  const PluginInfo& info = get(kind, name);
  return libraries_[static_cast<std::size_t>(&info - plugins_.data())];
}

void* PluginRegistry::create_raw(PluginKind kind, const std::string& name, const ParameterSet& params) const {
  const auto library = std::static_pointer_cast<LoadedLibrary>(library_handle(kind, name));
  void* object = nullptr;
  try {
    object = library->manifest->create(params);
  } catch (const Error&) {
    throw;  // ConfigError for inconsistent parameters, DeviceError, ...: already one clear line
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginFailure(std::string(plugin_kind_name(kind)) + " '" + name + "': construction failed: " + e.what() +
                        " (" + get(kind, name).library.string() + ")");
  } catch (...) {
    throw PluginFailure(std::string(plugin_kind_name(kind)) + " '" + name +
                        "': construction threw an exception that is not a std::exception (" +
                        get(kind, name).library.string() + ")");
  }
  if (!object) {
    throw PluginError(std::string(plugin_kind_name(kind)) + " '" + name + "': the factory returned nothing (" +
                      get(kind, name).library.string() + ")");
  }
  return object;
}

std::pair<std::string, ParameterSet> PluginRegistry::bind_section(PluginKind kind, const ConfigNode& node,
                                                                   const std::string& section) const {
  const std::string example = names(kind).empty() ? std::string("<name>") : names(kind).front();
  const ConfigNode* name_node = nullptr;
  if (node.is_scalar()) {
    name_node = &node;
  } else if (node.is_map()) {
    name_node = node.find("plugin");
    if (!name_node) {
      throw ConfigError(node.location().str() + ": " + section + ": missing key 'plugin' (name the " +
                        plugin_kind_name(kind) + " plugin: `plugin: " + example + "`)");
    }
    if (!name_node->is_scalar()) {
      throw ConfigError(name_node->location().str() + ": " + section + ": plugin must be a plugin name (write " +
                        "`plugin: " + example + "`)");
    }
  } else {
    throw ConfigError(node.location().str() + ": " + section + ": no " + plugin_kind_name(kind) +
                      " plugin configured (write `" + section + ": " + example + "` or a map with `plugin:`)");
  }

  const std::string& name = name_node->text();
  const PluginInfo* info = nullptr;
  try {
    info = &get(kind, name);
  } catch (const PluginError& e) {
    throw PluginError(name_node->location().str() + ": " + section + ": " + e.what());
  }
  const std::string owner = section + " '" + name + "'";
  ParameterSet params = node.is_map() ? bind_parameters(info->schema, node, owner, {"plugin"})
                                      : bind_parameters(info->schema, ConfigNode::null(node.location()), owner);
  return {name, std::move(params)};
}

}  // namespace reconplan
