# The simplex search core is core/reconplan/optimize/simplex_search (tests/optimize); the optimizer
# conformance suite over simplex and nlopt is tests/optimize/optimizer_plugins_test.cpp.
reconplan_add_plugin(KIND optimizer NAME simplex
  SOURCES simplex_optimizer.cpp
  TESTS simplex_plugin_test.cpp)
if(TARGET test_optimizer_simplex)
  # tests/optimize/plugin_registry_fixture.h; the test loads this plugin from the build tree.
  target_include_directories(test_optimizer_simplex PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  add_dependencies(test_optimizer_simplex reconplan_optimizer_simplex)
endif()
