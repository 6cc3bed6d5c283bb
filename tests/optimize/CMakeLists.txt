# Tests of the optimize module and of the optimizer plugins (simplex, nlopt).
#   test_optimize          scheduler, simplex core, callback bridge on analytic functions and an
#                          analytic test backend (no plugins needed)
#   test_optimize_nlopt    the NLopt search core (links the nlopt plugin's objects)
#   test_optimize_plugins  plugin conformance through the registry, and the real cpu engine
reconplan_add_test(NAME optimize
  SOURCES simplex_search_test.cpp callback_search_test.cpp view_scheduler_test.cpp)

if(TARGET reconplan_optimizer_nlopt_obj)
  reconplan_add_test(NAME optimize_nlopt SOURCES nlopt_search_test.cpp LIBS reconplan_optimizer_nlopt_obj)
endif()

reconplan_add_test(NAME optimize_plugins SOURCES optimizer_plugins_test.cpp engine_optimize_test.cpp)
foreach(_plugin reconplan_optimizer_simplex reconplan_optimizer_nlopt reconplan_backend_cpu reconplan_heuristic_smith2018)
  if(TARGET ${_plugin})
    add_dependencies(test_optimize_plugins ${_plugin})
  endif()
endforeach()

