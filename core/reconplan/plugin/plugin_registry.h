#pragma once
// Plugin discovery and loading (Boost.DLL). Search order: the paths given in the config
// (`plugins.paths`), then RECONPLAN_PLUGIN_PATH (':'-separated), then the build or install tree
// (<dir of the reconplan_core library>/reconplan/plugins). Files named reconplan_<kind>_<name>.so
// are inspected. A library stays loaded as long as any object it created lives.
#include <filesystem>
#include <memory>
#include <new>
#include <utility>
#include <string>
#include <vector>

#include "reconplan/config/config_node.h"
#include "reconplan/plugin/plugin.h"
#include "reconplan/util/error.h"

namespace reconplan {

struct PluginInfo {
  PluginKind kind;
  std::string name;
  std::string summary;
  std::filesystem::path library;
  ParameterSchema schema;
};

class PluginRegistry {
 public:
  /// Scans the search path. Libraries that fail to load or have a bad ABI/kind are remembered
  /// as problems (reported by `reconplan plugins` and in errors), not thrown, so that one broken
  /// file does not prevent using the others.
  static PluginRegistry discover(const std::vector<std::filesystem::path>& extra_paths = {});

  const std::vector<PluginInfo>& plugins() const { return plugins_; }
  const std::vector<std::string>& problems() const { return problems_; }
  const std::vector<std::filesystem::path>& searched() const { return searched_; }
  std::vector<std::string> names(PluginKind kind) const;
  /// nullptr if absent.
  const PluginInfo* find(PluginKind kind, const std::string& name) const;
  /// Throws PluginError naming the searched paths, the available names of that kind and the
  /// nearest match.
  const PluginInfo& get(PluginKind kind, const std::string& name) const;

  /// Loads (if needed) and constructs. `params` must have been bound against info.schema.
  template <class Interface>
  std::shared_ptr<Interface> create(const std::string& name, const ParameterSet& params) const {
    return std::shared_ptr<Interface>(
        static_cast<Interface*>(create_raw(PluginKindOf<Interface>::value, name, params)),
        deleter<Interface>(name));
  }

  /// Creates from a config section: either a scalar (the plugin name, all defaults) or a map
  /// with key `plugin` and the plugin's parameters. `section` names the section in errors.
  template <class Interface>
  std::shared_ptr<Interface> create_from_config(const ConfigNode& node, const std::string& section) const {
    auto [name, params] = bind_section(PluginKindOf<Interface>::value, node, section);
    return create<Interface>(name, params);
  }

  /// The plugin name and bound parameters of a config section (see create_from_config).
  std::pair<std::string, ParameterSet> bind_section(PluginKind kind, const ConfigNode& node,
                                                     const std::string& section) const;

 private:
  struct Library;
  void* create_raw(PluginKind kind, const std::string& name, const ParameterSet& params) const;
  /// Keeps the library alive until the object is deleted.
  std::shared_ptr<void> library_handle(PluginKind kind, const std::string& name) const;
  template <class Interface>
  auto deleter(const std::string& name) const {
    return [lib = library_handle(PluginKindOf<Interface>::value, name)](Interface* p) { delete p; };
  }

  std::vector<PluginInfo> plugins_;
  std::vector<std::string> problems_;
  std::vector<std::filesystem::path> searched_;
  std::vector<std::shared_ptr<void>> libraries_;  ///< one per entry of plugins_
};

/// Runs `call`, a call into plugin code, and turns anything it throws that is not a reconplan
/// Error (a std::exception, an int, ...) into a PluginFailure naming `who` (e.g. "optimizer
/// 'nelder_mead'"): a plugin may throw anything, and a non-std exception would otherwise end the
/// process in std::terminate. std::bad_alloc passes as it is (out of memory, not a plugin bug).
template <class Call>
decltype(auto) call_plugin(const std::string& who, Call&& call) {
  try {
    return std::forward<Call>(call)();
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginFailure(who + " failed: " + e.what() + " (a bug in the plugin; report it to its author)");
  } catch (...) {
    throw PluginFailure(who + " threw an exception that is not a std::exception (a bug in the plugin; report it "
                              "to its author)");
  }
}

/// "optimizer 'nelder_mead'": the plugin a config section names, for messages.
std::string plugin_label(const ConfigNode& section_node, const std::string& section);

/// The `plugins.paths` of a config (a list of directories or library files, or one string),
/// relative paths resolved against the directory of the file that set them. Throws ConfigError
/// with the location for anything else under `plugins:`.
std::vector<std::filesystem::path> plugin_search_paths(const ConfigNode& config);

/// <dir of the reconplan_core library>/reconplan/plugins: the build or install tree's plugins.
std::filesystem::path default_plugin_directory();

/// Inspects one library file: checks entry point, ABI version and kind. Throws PluginError with the
/// loader's message, "missing entry point", "ABI version N, expected M" or "unknown kind".
PluginInfo inspect_plugin_library(const std::filesystem::path& library);

}  // namespace reconplan
