# Baseline: greedy next-best-view selection from a candidate grid. Its tests cover all three
# baseline plugins (nadir_grid, oblique_grid, greedy_nbv) through the registry on a tiny scene.
reconplan_add_plugin(KIND optimizer NAME greedy_nbv
  SOURCES greedy_nbv_optimizer.cpp candidate_grid.cpp
  LIBS reconplan_planning
  TESTS baseline_plugins_test.cpp candidate_grid_test.cpp
  TEST_LIBS reconplan_planning)
if(TARGET test_optimizer_greedy_nbv)
  target_include_directories(test_optimizer_greedy_nbv PRIVATE "${PROJECT_SOURCE_DIR}/tests")  # plugin_registry_fixture.h
endif()
foreach(_plugin reconplan_optimizer_nadir_grid reconplan_optimizer_oblique_grid reconplan_optimizer_greedy_nbv
                reconplan_backend_cpu reconplan_heuristic_smith2018)
  if(TARGET test_optimizer_greedy_nbv AND TARGET ${_plugin})
    add_dependencies(test_optimizer_greedy_nbv ${_plugin})
  endif()
endforeach()
