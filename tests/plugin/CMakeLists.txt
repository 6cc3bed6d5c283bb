# Loader tests. The deliberately broken plugins are built into <build>/test-plugins, never into
# lib/reconplan/plugins, so normal discovery (and `reconplan plugins`) never sees them.
set(RECONPLAN_TEST_PLUGIN_DIR "${CMAKE_BINARY_DIR}/test-plugins")

# reconplan_add_test_plugin(<file name without .so> <source>): a loadable module like a real plugin.
function(reconplan_add_test_plugin file_name source)
  set(target "test_plugin_${file_name}")
  add_library(${target} MODULE "${source}")
  target_link_libraries(${target} PRIVATE reconplan_core reconplan_warnings)
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME "${file_name}"
    LIBRARY_OUTPUT_DIRECTORY "${RECONPLAN_TEST_PLUGIN_DIR}"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    BUILD_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  set_property(GLOBAL APPEND PROPERTY RECONPLAN_TEST_PLUGIN_TARGETS ${target})
endfunction()

reconplan_add_test_plugin(reconplan_tour_good test_plugins/good_tour.cpp)
# The same library under an optimizer's file name: its manifest says tour, so the kind is wrong.
reconplan_add_test_plugin(reconplan_optimizer_good test_plugins/good_tour.cpp)
reconplan_add_test_plugin(reconplan_tour_wrong_abi test_plugins/wrong_abi.cpp)
reconplan_add_test_plugin(reconplan_tour_unknown_kind test_plugins/unknown_kind.cpp)
reconplan_add_test_plugin(reconplan_tour_no_entry test_plugins/no_entry.cpp)
reconplan_add_test_plugin(reconplan_tour_unresolved test_plugins/unresolved.cpp)
reconplan_add_test_plugin(reconplan_tour_throwing test_plugins/throwing_tour.cpp)
reconplan_add_test_plugin(reconplan_tour_schema_throws test_plugins/schema_throws.cpp)

reconplan_add_test(NAME plugin SOURCES plugin_loader_test.cpp plugin_kind_test.cpp plugin_boundary_test.cpp
                               plugin_abi_test.cpp LIBS ${CMAKE_DL_LIBS})
get_property(_test_plugins GLOBAL PROPERTY RECONPLAN_TEST_PLUGIN_TARGETS)
add_dependencies(test_plugin ${_test_plugins})
target_compile_definitions(test_plugin PRIVATE RECONPLAN_TEST_PLUGIN_DIR="${RECONPLAN_TEST_PLUGIN_DIR}")
