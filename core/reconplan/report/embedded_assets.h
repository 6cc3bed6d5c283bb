#pragma once
// The files compiled into the report module (CMakeLists.txt): the page's template, style and
// script, and three.js with its orbit controls from Debian's libjs-three.
#include <string_view>

namespace reconplan::report {

enum class Asset { ReportHtml, ReportCss, ReportJs, ThreeJs, OrbitControlsJs };

/// The file's bytes as compiled in.
std::string_view embedded_asset(Asset asset);

}  // namespace reconplan::report
