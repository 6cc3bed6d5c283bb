#include "reconplan/proxy/georeference.h"

#include <cctype>
#include <cmath>
#include <regex>

namespace reconplan::proxy {

nlohmann::json Georeference::to_json() const {
  nlohmann::json j;
  j["epsg"] = epsg;
  j["crs_name"] = crs_name;
  j["wkt"] = wkt;
  j["origin"] = {origin.x(), origin.y(), origin.z()};
  j["known"] = known();
  return j;
}

std::string Georeference::definition() const {
  if (!wkt.empty()) return wkt;
  if (epsg != 0) return "EPSG:" + std::to_string(epsg);
  return crs_name;
}

int parse_epsg_code(const std::string& crs_name) {
  static const std::regex patterns[] = {
      std::regex(R"(^\s*EPSG\s*:\s*(\d+)\s*$)", std::regex::icase),
      std::regex(R"(^urn:ogc:def:crs:EPSG:[^:]*:(\d+)$)", std::regex::icase),
      std::regex(R"(^https?://www\.opengis\.net/def/crs/EPSG/[^/]+/(\d+)/?$)", std::regex::icase),
  };
  std::smatch match;
  for (const auto& pattern : patterns)
    if (std::regex_match(crs_name, match, pattern)) {
      try {
        return std::stoi(match[1].str());
      } catch (const std::exception&) {
        return 0;
      }
    }
  return 0;
}

}  // namespace reconplan::proxy
