# reconplan_report (issue 18): report.html, one self-contained page that shows a plan in the
# browser (three.js WebGL view, map, summary, flights, plots), written by `reconplan plan` and
# `reconplan report OUT_DIR`. The page's HTML/CSS/JS (assets/) and three.js with its orbit
# controls from Debian's libjs-three are compiled in as byte arrays, so that the page works
# offline and the binary needs no data files at run time.
find_package(GDAL CONFIG REQUIRED)  # CRS → WGS84 for the map of a georeferenced proxy

set(RECONPLAN_THREE_JS_DIR "/usr/share/javascript/three" CACHE PATH
    "three.js r111 or later (Debian: libjs-three): three.min.js and examples/js/controls/OrbitControls.js")
set(_report_assets
  "report_html|${CMAKE_CURRENT_SOURCE_DIR}/assets/report.html"
  "report_css|${CMAKE_CURRENT_SOURCE_DIR}/assets/report.css"
  "report_js|${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js"
  "three_js|${RECONPLAN_THREE_JS_DIR}/three.min.js"
  "orbit_controls_js|${RECONPLAN_THREE_JS_DIR}/examples/js/controls/OrbitControls.js")

set(_embed_script "${CMAKE_CURRENT_BINARY_DIR}/embed_report_asset.cmake")
file(CONFIGURE OUTPUT "${_embed_script}" @ONLY CONTENT [==[
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR size "${hex_length} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
file(WRITE "${OUTPUT}" "// Generated from ${INPUT} by core/reconplan/report/CMakeLists.txt; do not edit.\n"
  "#include <cstddef>\nnamespace reconplan::report::detail {\n"
  "extern const unsigned char k_${SYMBOL}[];\nextern const std::size_t k_${SYMBOL}_size;\n"
  "const unsigned char k_${SYMBOL}[] = {${bytes} 0x00};\nconst std::size_t k_${SYMBOL}_size = ${size};\n}\n")
]==])

set(_asset_sources "")
foreach(_asset IN LISTS _report_assets)
  string(REPLACE "|" ";" _parts "${_asset}")
  list(GET _parts 0 _symbol)
  list(GET _parts 1 _input)
  if(NOT EXISTS "${_input}")
    message(FATAL_ERROR "reconplan report: ${_input} not found. Install Debian's libjs-three "
                        "(bash scripts/install-deps.sh) or set RECONPLAN_THREE_JS_DIR.")
  endif()
  set(_output "${CMAKE_CURRENT_BINARY_DIR}/generated/${_symbol}_data.cpp")
  add_custom_command(OUTPUT "${_output}"
    COMMAND "${CMAKE_COMMAND}" "-DINPUT=${_input}" "-DOUTPUT=${_output}" "-DSYMBOL=${_symbol}" -P "${_embed_script}"
    DEPENDS "${_input}" "${_embed_script}"
    COMMENT "Embedding ${_symbol} into the plan report")
  list(APPEND _asset_sources "${_output}")
endforeach()

reconplan_add_module(NAME report LIBS reconplan_pipeline PRIVATE_LIBS GDAL::GDAL)
target_sources(reconplan_report PRIVATE ${_asset_sources})
