// A plugin built against a future ABI: the loader must refuse it before reading anything but the
// version (the rest of the manifest is deliberately garbage).
#include <boost/config.hpp>

namespace {
struct FutureManifest {
  int abi_version;
  const char* something_else_entirely;
};
const FutureManifest kManifest{999, "not a kind"};
}  // namespace

extern "C" BOOST_SYMBOL_EXPORT const void* reconplan_plugin_entry() { return &kManifest; }
