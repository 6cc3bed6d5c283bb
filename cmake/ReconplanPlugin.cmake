# reconplan_add_plugin(KIND <heuristic|backend|optimizer|tour> NAME <name>
#                      SOURCES <files...> [CUDA_SOURCES <files...>] [LIBS <targets...>]
#                      [TESTS <files...>] [TEST_LIBS <targets...>])
#
# One call per plugin (as Mitsuba's add_plugin): builds the sources into an object library
# reconplan_<kind>_<name>_obj, the loadable module reconplan_<kind>_<name>.so in
# lib/reconplan/plugins/, and, if TESTS are given, a GoogleTest executable that links the
# plugin's objects directly so its internals can be unit-tested.
# CUDA_SOURCES are compiled only where nvcc was found (RECONPLAN_HAVE_CUDA); the plugin then
# gets RECONPLAN_WITH_CUDA=1.
# A folder that sets RECONPLAN_PLUGIN_OUTPUT_DIRECTORY to another directory before adding a plugin
# (tests/example_plugins) gets the library there: found only through `plugins.paths` or
# RECONPLAN_PLUGIN_PATH, not installed, and not among the shipped plugins (RECONPLAN_PLUGIN_TARGETS).
function(reconplan_add_plugin)
  cmake_parse_arguments(P "" "KIND;NAME" "SOURCES;CUDA_SOURCES;LIBS;TESTS;TEST_LIBS" ${ARGN})
  if(NOT P_KIND OR NOT P_NAME)
    message(FATAL_ERROR "reconplan_add_plugin needs KIND and NAME")
  endif()
  set(target "reconplan_${P_KIND}_${P_NAME}")
  set(sources ${P_SOURCES})
  if(RECONPLAN_HAVE_CUDA AND P_CUDA_SOURCES)
    list(APPEND sources ${P_CUDA_SOURCES})
  endif()
  add_library(${target}_obj OBJECT ${sources})
  target_link_libraries(${target}_obj PUBLIC reconplan_core ${P_LIBS} PRIVATE reconplan_warnings)
  target_include_directories(${target}_obj PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
  set_target_properties(${target}_obj PROPERTIES CXX_VISIBILITY_PRESET hidden CUDA_VISIBILITY_PRESET hidden
                                                 VISIBILITY_INLINES_HIDDEN ON)
  if(RECONPLAN_HAVE_CUDA AND P_CUDA_SOURCES)
    target_compile_definitions(${target}_obj PUBLIC RECONPLAN_WITH_CUDA=1)
    set_target_properties(${target}_obj PROPERTIES CUDA_SEPARABLE_COMPILATION OFF)
    target_link_libraries(${target}_obj PUBLIC CUDA::cudart_static)
  endif()

  add_library(${target} MODULE $<TARGET_OBJECTS:${target}_obj>)
  target_link_libraries(${target} PRIVATE ${target}_obj)
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME "${target}"
    LIBRARY_OUTPUT_DIRECTORY "${RECONPLAN_PLUGIN_OUTPUT_DIRECTORY}"
    BUILD_RPATH "$ORIGIN/../..;$ORIGIN"
    INSTALL_RPATH "$ORIGIN/../..")
  if(RECONPLAN_PLUGIN_OUTPUT_DIRECTORY STREQUAL "${CMAKE_BINARY_DIR}/${RECONPLAN_PLUGIN_SUBDIR}")
    install(TARGETS ${target} LIBRARY DESTINATION "${RECONPLAN_PLUGIN_SUBDIR}")
    set_property(GLOBAL APPEND PROPERTY RECONPLAN_PLUGIN_TARGETS ${target})
  endif()

  if(RECONPLAN_BUILD_TESTS AND P_TESTS)
    reconplan_add_test(NAME "${P_KIND}_${P_NAME}" SOURCES ${P_TESTS} LIBS ${target}_obj ${P_TEST_LIBS})
  endif()
endfunction()

# reconplan_add_test(NAME <name> SOURCES <files...> [LIBS <targets...>])
# A GoogleTest executable test_<name> in bin/, registered with CTest under the prefix "<name>.".
function(reconplan_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  string(REPLACE "/" "_" exe "test_${T_NAME}")
  add_executable(${exe} ${T_SOURCES})
  target_link_libraries(${exe} PRIVATE reconplan_core ${T_LIBS} GTest::gtest GTest::gtest_main reconplan_warnings)
  target_compile_definitions(${exe} PRIVATE
    RECONPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RECONPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  include(GoogleTest)
  gtest_discover_tests(${exe} TEST_PREFIX "${T_NAME}." DISCOVERY_MODE PRE_TEST
                       PROPERTIES ENVIRONMENT "RECONPLAN_PLUGIN_PATH=")
  set_property(GLOBAL APPEND PROPERTY RECONPLAN_TEST_TARGETS ${exe})
endfunction()
