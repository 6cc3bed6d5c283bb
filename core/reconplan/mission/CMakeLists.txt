# Mission files (issue 5): views and trajectory in ENU and geodetic coordinates, QGroundControl
# plans (PX4 and ArduPilot), KML, GeoJSON, Litchi CSV and a COLMAP model of the planned cameras.
# PROJ converts the local frame of a georeferenced input (proxy Georeference) to WGS 84.
# Debian ships GeographicLib's find module outside CMake's default module path.
list(APPEND CMAKE_MODULE_PATH "/usr/share/cmake/geographiclib")
find_package(GeographicLib REQUIRED)
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib INTERFACE IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${GeographicLib_LIBRARIES}")
endif()
reconplan_add_module(NAME mission LIBS reconplan_trajectory reconplan_proxy
                     PRIVATE_LIBS GeographicLib::GeographicLib PROJ::proj)
