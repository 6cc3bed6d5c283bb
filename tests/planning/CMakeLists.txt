# Planning tests: initial networks, the SVG histogram, and the evaluation of a view set end to end
# through the plugin registry (so the heuristic and backend plugins must be built first).
reconplan_add_test(NAME planning
  SOURCES initial_views_test.cpp initial_views_terrain_test.cpp evaluation_test.cpp
  LIBS reconplan_planning)
foreach(_plugin reconplan_backend_cpu reconplan_heuristic_smith2018 reconplan_heuristic_furukawa2010)
  if(TARGET ${_plugin})
    add_dependencies(test_planning ${_plugin})
  endif()
endforeach()
