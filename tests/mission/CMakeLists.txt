reconplan_add_test(NAME mission SOURCES mission_formats_test.cpp plan_missions_test.cpp geodetic_frame_test.cpp
                   mission_sequencing_test.cpp mission_gimbal_test.cpp LIBS reconplan_mission)
target_include_directories(test_mission PRIVATE "${PROJECT_SOURCE_DIR}/tests")

# The mission files of georeferenced plans against an independent PROJ transformation (pyproj):
# `reconplan export` of a synthetic plan reaching 10 km in five CRSs, and `reconplan plan` on a
# GDAL-written GeoTIFF and the CityJSON sample. Skipped (77) where pyproj or GDAL's bindings are missing.
# Debian's interpreter first: python3-pyproj and python3-gdal are installed for it (a pyenv or
# virtualenv python3 earlier on PATH would not see them).
find_program(RECONPLAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(RECONPLAN_PYTHON3 python3)
if(RECONPLAN_PYTHON3 AND TARGET reconplan)
  foreach(_mode export plan)
    add_test(NAME mission.georeference.${_mode}
             COMMAND ${RECONPLAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/georeferenced_missions_test.py
                     $<TARGET_FILE:reconplan> ${_mode})
    set_tests_properties(mission.georeference.${_mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()
