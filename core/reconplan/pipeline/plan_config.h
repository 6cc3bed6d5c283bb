#pragma once
// Validation of a whole plan configuration: every top-level key is known, and every section binds
// against its schema (core sections) or its plugin's schema (heuristic, backend, optimizer, tour).
// Errors are ConfigErrors pointing at file:line:column, raised before any work starts.
#include <string>
#include <vector>

#include "reconplan/config/config_node.h"
#include "reconplan/config/parameters.h"
#include "reconplan/plugin/plugin_registry.h"

namespace reconplan {

/// The top-level keys a plan config may have.
const std::vector<std::string>& plan_config_sections();

/// The `airspace` section's schema: the model choice and the parameters of every model.
ParameterSchema plan_airspace_schema();

/// True if a plugin section is switched off (`optimizer: none` or `~`): its stage is skipped.
bool section_disabled(const ConfigNode* section);

/// Throws the first ConfigError / PluginError of the config.
void validate_plan_config(const ConfigNode& root, const PluginRegistry& registry);

}  // namespace reconplan
