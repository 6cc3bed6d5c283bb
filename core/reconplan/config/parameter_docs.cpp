#include "reconplan/config/parameter_docs.h"

namespace reconplan {
namespace {

// A table cell: '|' would end the cell, a newline the row.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string code(const std::string& text) {
  if (text.empty()) return {};
  std::string out(1, '`');  // appended, not `+`: GCC 12 warns (-Wrestrict) on "`" + cell(text) + "`"
  out += cell(text);
  out += '`';
  return out;
}

}  // namespace

std::string parameter_table_markdown(const ParameterSchema& schema) {
  if (schema.specs().empty()) return "No parameters.\n";
  std::string out = "| key | type | default | allowed | unit | description |\n|---|---|---|---|---|---|\n";
  for (const ParamSpec& spec : schema.specs()) {
    const std::string value = spec.default_value ? param_value_text(*spec.default_value) : std::string();
    const std::string shown_default = !spec.default_value ? "(required)" : value.empty() ? "\"\"" : code(value);
    out += "| `" + spec.name + "` | " + param_type_name(spec.type) + " | " + shown_default + " | " +
           cell(param_constraint_text(spec)) + " | " + cell(spec.unit) + " | " + cell(spec.doc) + " |\n";
  }
  return out;
}

}  // namespace reconplan
