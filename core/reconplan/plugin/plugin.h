#pragma once
// The plugin ABI. Every plugin is one shared library with one exported entry point,
// `reconplan_plugin_entry`, that returns its manifest. The loader reads `abi_version` (always the
// first member, so it can be read whatever the rest of the layout is), then `kind`, and only then
// the schema and the factory.
//
// A plugin source file ends with, for example:
//   RECONPLAN_EXPORT_PLUGIN(reconplan::Heuristic, Smith2018Heuristic, "smith2018",
//                           "Smith et al. 2018 pairwise reconstructability (Eq. 2-6)")
// where the class has `static ParameterSchema schema();` and a constructor taking
// `const ParameterSet&`.
#include <memory>
#include <string>

#include <boost/config.hpp>

#include "reconplan/config/parameters.h"

namespace reconplan {

/// Bumped whenever the interface plugins are compiled against changes incompatibly; the test
/// PluginAbi.VersionMovesWithTheInterfaceHeaders (tests/plugin/plugin_abi_test.cpp) fails when the
/// interface headers change without it moving (record: plugin_abi.txt). 2: Backend's vtable
/// (BackendSpecs, move_views pure) and BackendBase. 4: Heuristic's vtable (specs() and
/// HeuristicSpecs in place of has_device_code()). 5: tsp::LocalSearchOptions lost start_cost (tour
/// plugins pass it to improve_tour; the header is outside the hashed roots, so this one was moved
/// by hand).
inline constexpr int kPluginAbiVersion = 5;

enum class PluginKind { Heuristic, Backend, Optimizer, Tour };
const char* plugin_kind_name(PluginKind kind);     ///< "heuristic", "backend", "optimizer", "tour"
/// Throws PluginError listing the valid kinds if the name is unknown.
PluginKind plugin_kind_from_name(const std::string& name);

class Heuristic;
class Backend;
class Optimizer;
class TourSolver;

template <class Interface> struct PluginKindOf;
template <> struct PluginKindOf<Heuristic> { static constexpr PluginKind value = PluginKind::Heuristic; };
template <> struct PluginKindOf<Backend> { static constexpr PluginKind value = PluginKind::Backend; };
template <> struct PluginKindOf<Optimizer> { static constexpr PluginKind value = PluginKind::Optimizer; };
template <> struct PluginKindOf<TourSolver> { static constexpr PluginKind value = PluginKind::Tour; };

struct PluginManifest {
  int abi_version;           ///< must stay the first member
  const char* kind;          ///< plugin_kind_name() of the interface it implements
  const char* name;          ///< unique within its kind, e.g. "smith2018"
  const char* summary;       ///< one line for `reconplan plugins`
  ParameterSchema (*schema)();
  /// Returns a new object of the kind's interface type, as void* (the loader casts it back after
  /// checking the kind). May throw ConfigError for parameter combinations the schema cannot express.
  void* (*create)(const ParameterSet& params);
};

using PluginEntryFunction = const PluginManifest*();
inline constexpr const char* kPluginEntrySymbol = "reconplan_plugin_entry";

}  // namespace reconplan

#define RECONPLAN_EXPORT_PLUGIN(Interface, Class, Name, Summary)                                   \
  namespace {                                                                                     \
  void* reconplan_plugin_create_(const ::reconplan::ParameterSet& params) {                       \
    return static_cast<void*>(static_cast<Interface*>(new Class(params)));                        \
  }                                                                                               \
  }                                                                                               \
  RECONPLAN_EXPORT_PLUGIN_FACTORY(Interface, &Class::schema, &reconplan_plugin_create_, Name, Summary)

/// The entry point of a plugin whose objects are made by `Create` (void* (const ParameterSet&)),
/// e.g. one that can only explain why it cannot run in this build.
#define RECONPLAN_EXPORT_PLUGIN_FACTORY(Interface, Schema, Create, Name, Summary)                  \
  extern "C" BOOST_SYMBOL_EXPORT const ::reconplan::PluginManifest* reconplan_plugin_entry() {    \
    static const ::reconplan::PluginManifest manifest{                                            \
        ::reconplan::kPluginAbiVersion,                                                           \
        ::reconplan::plugin_kind_name(::reconplan::PluginKindOf<Interface>::value), Name, Summary, \
        Schema, Create};                                                                          \
    return &manifest;                                                                             \
  }
