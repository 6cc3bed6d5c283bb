#pragma once
// The core sections of a plan config with their schemas, in the order of configs/default.yaml:
// what `reconplan parameters` prints and docs/parameters.md lists. The plugin sections
// (heuristic, backend, optimizer, tour) take the chosen plugin's schema.
#include <string>
#include <vector>

#include "reconplan/config/parameters.h"

namespace reconplan {

struct ConfigSectionDoc {
  std::string name;     ///< the top-level key
  std::string summary;  ///< one line
  ParameterSchema schema;
  std::string notes;  ///< keys read outside the schema (lists, maps), or empty
};

std::vector<ConfigSectionDoc> core_config_sections();

}  // namespace reconplan
