# Tests of the optimize module and of the optimizer plugins (simplex, nlopt).
#   test_optimize          scheduler, simplex core, callback bridge on analytic functions and an
#                          analytic test backend (no plugins needed)
#   test_optimize_plugins  plugin conformance through the registry, and the real cpu engine
# What is specific to one optimizer plugin (the NLopt search core, one plugin's parameters) is
# tested in the plugin's folder, declared by its reconplan_add_plugin() call.
reconplan_add_test(NAME optimize
  SOURCES simplex_search_test.cpp callback_search_test.cpp view_scheduler_test.cpp)

reconplan_add_test(NAME optimize_plugins SOURCES optimizer_plugins_test.cpp engine_optimize_test.cpp)
foreach(_plugin reconplan_optimizer_simplex reconplan_optimizer_nlopt reconplan_backend_cpu reconplan_heuristic_smith2018)
  if(TARGET ${_plugin})
    add_dependencies(test_optimize_plugins ${_plugin})
  endif()
endforeach()

