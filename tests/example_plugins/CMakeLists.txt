# A plugin is one folder: pair_count/ is an example heuristic outside core/ and plugins/, built by
# its one reconplan_add_plugin() call into <build>/test-plugins/examples (so that normal discovery
# and `reconplan plugins` never list it), and loaded by the test through `plugins.paths`.
set(RECONPLAN_PLUGIN_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/test-plugins/examples")
add_subdirectory(pair_count)

reconplan_add_test(NAME example_plugins SOURCES example_heuristic_test.cpp LIBS reconplan_planning)
target_compile_definitions(test_example_plugins PRIVATE
  RECONPLAN_EXAMPLE_PLUGIN_DIR="${RECONPLAN_PLUGIN_OUTPUT_DIRECTORY}")
foreach(_plugin reconplan_heuristic_pair_count reconplan_backend_cpu reconplan_heuristic_smith2018)
  if(TARGET ${_plugin})
    add_dependencies(test_example_plugins ${_plugin})
  endif()
endforeach()
