# Plugin conformance: every plugin built in this tree is discovered, constructs with its defaults
# and rejects an unknown parameter. The test depends on all plugin targets (complete here, since
# the top-level CMakeLists.txt adds tests/ after plugins/), and it knows their names, so a plugin
# that is built but cannot be discovered or loaded fails the test.
reconplan_add_test(NAME conformance SOURCES plugin_conformance_test.cpp)
get_property(_plugin_targets GLOBAL PROPERTY RECONPLAN_PLUGIN_TARGETS)
if(_plugin_targets)
  add_dependencies(test_conformance ${_plugin_targets})
endif()
string(REPLACE ";" "," _plugin_list "${_plugin_targets}")
target_compile_definitions(test_conformance PRIVATE
  RECONPLAN_BUILT_PLUGINS="${_plugin_list}"
  RECONPLAN_BUILD_PLUGIN_DIR="${RECONPLAN_PLUGIN_OUTPUT_DIRECTORY}")

# The `reconplan plugins` command on the build tree: one row per kind, and one clear error line
# for an unknown name. (Tests of the command's output format, not of the plugins.)
add_test(NAME conformance.cli.plugins_lists_every_kind COMMAND reconplan plugins)
set_tests_properties(conformance.cli.plugins_lists_every_kind PROPERTIES
  ENVIRONMENT "RECONPLAN_PLUGIN_PATH="
  PASS_REGULAR_EXPRESSION "KIND +NAME +SUMMARY\nheuristic .*\nbackend .*\noptimizer .*\ntour ")
add_test(NAME conformance.cli.plugins_unknown_name COMMAND reconplan plugins no_such_plugin_xyz)
set_tests_properties(conformance.cli.plugins_unknown_name PROPERTIES
  ENVIRONMENT "RECONPLAN_PLUGIN_PATH="
  PASS_REGULAR_EXPRESSION "\\[error\\] unknown plugin 'no_such_plugin_xyz' \\(.*available: .*searched: ")
