#pragma once
// Internal to the mission module: RAII for PROJ objects and the choice of a transformation, with
// the checks that keep a missing grid from passing silently (see geodetic.h).
#include <memory>
#include <string>

#include <proj.h>

namespace reconplan::proj {

struct PjDeleter {
  void operator()(PJ* p) const { proj_destroy(p); }
};
using PjPtr = std::unique_ptr<PJ, PjDeleter>;

/// One PROJ context per frame (PROJ contexts are not shared between threads).
class Context {
 public:
  Context();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  PJ_CONTEXT* get() const { return ctx_; }
  /// The last error of this context, for messages.
  std::string last_error() const;

 private:
  PJ_CONTEXT* ctx_;
};

/// proj_create of a CRS definition (EPSG:code, WKT, PROJJSON, URN); throws InputError naming `what`.
PjPtr create(const Context& ctx, const std::string& definition, const std::string& what);
/// The compound CRS horizontal + vertical.
PjPtr compound(const Context& ctx, const PJ* horizontal, const PJ* vertical);
std::string name_of(const PJ* object);

/// A single operation from source to target, axis order normalized (easting/longitude first):
/// the one PROJ picks (as cs2cs and pyproj do) for the point `at` (source coordinates).
struct Operation {
  PjPtr op;
  std::string name;
  double accuracy_m = -1;  ///< -1: unknown
  bool ballpark = false;   ///< PROJ had only a ballpark transformation (a grid is missing)
  /// Transforms (x, y, z) in place; throws Error if PROJ fails (e.g. outside the grid).
  void transform(double& x, double& y, double& z, PJ_DIRECTION direction = PJ_FWD) const;
};
Operation choose_operation(const Context& ctx, const PJ* source, const PJ* target, double x, double y, double z);

/// What the best operation from source to target near (lon, lat) needs and is not installed:
/// "<operation> needs <grid> (<url>)"; empty if nothing is missing or PROJ knows no better one.
std::string missing_grids(const Context& ctx, const PJ* source, const PJ* target, double lon_deg, double lat_deg);
/// Where PROJ looks for grids, and how to get one onto an offline machine.
std::string grid_install_hint();

}  // namespace reconplan::proj
