#pragma once
// Internal to the mission module: mission.vertical_datum as a PROJ vertical CRS.
#include <optional>
#include <string>

#include "reconplan/mission/proj_support.h"

namespace reconplan {

/// The vertical CRS that `vertical_datum` names: nullopt for auto and ellipsoidal, "EPSG:5773"
/// for egm96, "EPSG:3855" for egm2008, the code itself for EPSG:<code>. Throws ConfigError otherwise.
std::optional<std::string> vertical_datum_definition(const std::string& vertical_datum);
/// The vertical CRS of `definition`; throws ConfigError if it is not a vertical CRS.
proj::PjPtr vertical_crs(const proj::Context& ctx, const std::string& definition);

}  // namespace reconplan
