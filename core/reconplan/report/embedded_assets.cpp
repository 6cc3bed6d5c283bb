#include "reconplan/report/embedded_assets.h"

#include <cstddef>

namespace reconplan::report {
namespace detail {
// Defined in the generated *_data.cpp files (CMakeLists.txt).
extern const unsigned char k_report_html[], k_report_css[], k_report_js[], k_three_js[], k_orbit_controls_js[];
extern const std::size_t k_report_html_size, k_report_css_size, k_report_js_size, k_three_js_size,
    k_orbit_controls_js_size;
}  // namespace detail

namespace {
std::string_view view_of(const unsigned char* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}
}  // namespace

std::string_view embedded_asset(Asset asset) {
  using namespace detail;
  switch (asset) {
    case Asset::ReportHtml: return view_of(k_report_html, k_report_html_size);
    case Asset::ReportCss: return view_of(k_report_css, k_report_css_size);
    case Asset::ReportJs: return view_of(k_report_js, k_report_js_size);
    case Asset::ThreeJs: return view_of(k_three_js, k_three_js_size);
    case Asset::OrbitControlsJs: return view_of(k_orbit_controls_js, k_orbit_controls_js_size);
  }
  return {};
}

}  // namespace reconplan::report
