// libFuzzer target: the YAML config parser (yaml-cpp plus reconplan's conversion, alias and depth
// limits and quote check), then the resolved config's YAML and JSON forms.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "reconplan/config/config_node.h"
#include "reconplan/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const reconplan::ConfigNode node = reconplan::parse_yaml_string(text, "fuzz.yaml");
    (void)node.to_yaml();
    (void)node.to_json().dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  } catch (const reconplan::ConfigError&) {
  }
  return 0;
}
