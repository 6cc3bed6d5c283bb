#include "reconplan/mission/proj_support.h"

#include <cmath>

#include <fmt/format.h>
#include <proj_experimental.h>

#include "reconplan/util/error.h"

namespace reconplan::proj {

Context::Context() : ctx_(proj_context_create()) {
  if (ctx_ == nullptr) throw Error("PROJ: cannot create a context (out of memory?)");
  // PROJ would print each missing grid to stderr while listing candidates; the frame reports
  // what is missing itself, once and with what to do.
  proj_log_level(ctx_, PJ_LOG_NONE);
}

Context::~Context() { proj_context_destroy(ctx_); }

std::string Context::last_error() const {
  const int err = proj_context_errno(ctx_);
  const char* text = err ? proj_context_errno_string(ctx_, err) : nullptr;
  return text ? text : "unknown PROJ error";
}

PjPtr create(const Context& ctx, const std::string& definition, const std::string& what) {
  PjPtr p(proj_create(ctx.get(), definition.c_str()));
  if (!p) {
    throw InputError(fmt::format("{}: PROJ does not know the reference system '{}' ({}); give an EPSG code "
                                 "(e.g. EPSG:32631, EPSG:7415) or a WKT definition",
                                 what, definition.size() > 200 ? definition.substr(0, 200) + "..." : definition,
                                 ctx.last_error()));
  }
  return p;
}

PjPtr compound(const Context& ctx, const PJ* horizontal, const PJ* vertical) {
  const std::string name = name_of(horizontal) + " + " + name_of(vertical);
  // (PROJ 9.1 takes non-const pointers but does not modify them.)
  PjPtr p(proj_create_compound_crs(ctx.get(), name.c_str(), const_cast<PJ*>(horizontal), const_cast<PJ*>(vertical)));
  if (!p) throw InputError("PROJ cannot combine " + name + " into a compound CRS: " + ctx.last_error());
  return p;
}

std::string name_of(const PJ* object) {
  const char* name = object ? proj_get_name(object) : nullptr;
  return name ? name : "unnamed";
}

void Operation::transform(double& x, double& y, double& z, PJ_DIRECTION direction) const {
  PJ_COORD c = proj_coord(x, y, z, 0.0);
  proj_errno_reset(op.get());
  c = proj_trans(op.get(), direction, c);
  if (!std::isfinite(c.xyz.x) || !std::isfinite(c.xyz.y) || !std::isfinite(c.xyz.z) || c.xyz.x == HUGE_VAL) {
    throw Error(fmt::format("PROJ: '{}' failed at ({:.3f}, {:.3f}, {:.3f}): {}", name, x, y, z,
                            proj_errno_string(proj_errno(op.get()))));
  }
  x = c.xyz.x;
  y = c.xyz.y;
  z = c.xyz.z;
}

Operation choose_operation(const Context& ctx, const PJ* source, const PJ* target, double x, double y, double z) {
  PjPtr candidates(proj_create_crs_to_crs_from_pj(ctx.get(), source, target, nullptr, nullptr));
  if (!candidates) {
    throw InputError(fmt::format("PROJ finds no transformation from {} to {}: {}", name_of(source), name_of(target),
                                 ctx.last_error()));
  }
  PjPtr normalized(proj_normalize_for_visualization(ctx.get(), candidates.get()));
  if (!normalized) throw InputError("PROJ: cannot normalize the axis order of " + name_of(candidates.get()));
  // PROJ picks among its candidates per point, by area of use and available grids. One frame uses
  // one operation (the one picked at its origin), so that a mission never jumps between two.
  PJ_COORD c = proj_trans(normalized.get(), PJ_FWD, proj_coord(x, y, z, 0.0));
  if (!std::isfinite(c.xyz.x) || c.xyz.x == HUGE_VAL) {
    throw InputError(fmt::format("PROJ cannot transform ({:.3f}, {:.3f}, {:.3f}) from {} to {}: {}", x, y, z,
                                 name_of(source), name_of(target), proj_errno_string(proj_errno(normalized.get()))));
  }
  Operation chosen;
  chosen.op.reset(proj_trans_get_last_used_operation(normalized.get()));
  if (!chosen.op) chosen.op = std::move(normalized);  // a single candidate: P is the operation
  chosen.name = name_of(chosen.op.get());
  chosen.accuracy_m = proj_coordoperation_get_accuracy(ctx.get(), chosen.op.get());
  chosen.ballpark = proj_coordoperation_has_ballpark_transformation(ctx.get(), chosen.op.get()) != 0;
  return chosen;
}

std::string missing_grids(const Context& ctx, const PJ* source, const PJ* target, double lon_deg, double lat_deg) {
  PJ_OPERATION_FACTORY_CONTEXT* factory = proj_create_operation_factory_context(ctx.get(), nullptr);
  if (factory == nullptr) return "";
  proj_operation_factory_context_set_grid_availability_use(ctx.get(), factory, PROJ_GRID_AVAILABILITY_IGNORED);
  proj_operation_factory_context_set_allow_ballpark_transformations(ctx.get(), factory, 0);
  proj_operation_factory_context_set_spatial_criterion(ctx.get(), factory, PROJ_SPATIAL_CRITERION_PARTIAL_INTERSECTION);
  proj_operation_factory_context_set_area_of_interest(ctx.get(), factory, lon_deg, lat_deg, lon_deg, lat_deg);
  PJ_OBJ_LIST* list = proj_create_operations(ctx.get(), source, target, factory);
  std::string out;
  const int count = list ? proj_list_get_count(list) : 0;
  for (int i = 0; i < count && out.empty(); ++i) {  // the best (first) operation that lacks a grid
    PjPtr op(proj_list_get(ctx.get(), list, i));
    if (!op) continue;
    std::string grids;
    for (int g = 0; g < proj_coordoperation_get_grid_used_count(ctx.get(), op.get()); ++g) {
      const char *short_name = nullptr, *full_name = nullptr, *package = nullptr, *url = nullptr;
      int direct = 0, open = 0, available = 0;
      if (!proj_coordoperation_get_grid_used(ctx.get(), op.get(), g, &short_name, &full_name, &package, &url, &direct,
                                             &open, &available) ||
          available) {
        continue;
      }
      grids += fmt::format("{}{}{}", grids.empty() ? "" : ", ", short_name ? short_name : "?",
                           url && *url ? fmt::format(" ({})", url) : "");
    }
    if (!grids.empty()) out = fmt::format("'{}' needs the grid {}", name_of(op.get()), grids);
  }
  if (list) proj_list_destroy(list);
  proj_operation_factory_context_destroy(factory);
  return out;
}

std::string grid_install_hint() {
  const PJ_INFO info = proj_info();
  std::string paths = info.searchpath ? info.searchpath : "";
  for (char& c : paths)
    if (c == ';') c = ' ';
  return "download the grid file on a machine with internet access (https://cdn.proj.org/<name>) and copy it into "
         "one of PROJ's directories (" +
         paths + ") or into a directory named by the PROJ_DATA environment variable, then run again (or `reconplan "
         "export` on the plan's output directory)";
}

}  // namespace reconplan::proj
