#pragma once
// Markdown for parameter schemas: docs/parameters.md is generated from the schemas with
// `reconplan parameters --markdown`, so the documented keys, defaults and ranges are the ones the
// code binds.
#include <string>

#include "reconplan/config/parameters.h"

namespace reconplan {

/// A table with one row per parameter: key, type, default, allowed values, unit, description.
std::string parameter_table_markdown(const ParameterSchema& schema);

}  // namespace reconplan
