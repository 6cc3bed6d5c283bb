# The optimizer comparison benchmark (issue 6 figures): a program, not a test.
if(TARGET reconplan_pipeline)
  add_executable(bench_optimize bench_optimize.cpp)
  target_link_libraries(bench_optimize PRIVATE reconplan_core reconplan_planning reconplan_proxy reconplan_pipeline
                                               reconplan_warnings)
  foreach(_plugin reconplan_optimizer_simplex reconplan_optimizer_nlopt reconplan_backend_cpu reconplan_heuristic_smith2018)
    if(TARGET ${_plugin})
      add_dependencies(bench_optimize ${_plugin})
    endif()
  endforeach()
endif()
