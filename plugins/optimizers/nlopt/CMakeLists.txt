reconplan_add_plugin(KIND optimizer NAME nlopt
  SOURCES nlopt_search.cpp nlopt_optimizer.cpp
  LIBS NLopt::nlopt
  TESTS nlopt_search_test.cpp nlopt_plugin_test.cpp)
if(TARGET test_optimizer_nlopt)
  # The analytic fixtures of tests/optimize; the plugin test loads this plugin from the build tree.
  target_include_directories(test_optimizer_nlopt PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  add_dependencies(test_optimizer_nlopt reconplan_optimizer_nlopt)
endif()
