# End-to-end tests through the reconplan executable (plan a real input file, then score the plan
# directory with `reconplan evaluate PLAN_DIR`). They need the CLI and the plugins it plans with.
reconplan_add_test(NAME cli SOURCES plan_dir_evaluation_test.cpp parameters_doc_test.cpp)
target_compile_definitions(test_cli PRIVATE RECONPLAN_EXECUTABLE="$<TARGET_FILE:reconplan>")
add_dependencies(test_cli reconplan)
get_property(_plugins GLOBAL PROPERTY RECONPLAN_PLUGIN_TARGETS)
if(_plugins)
  add_dependencies(test_cli ${_plugins})
endif()
