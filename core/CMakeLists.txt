# The core, in modules with a bottom-to-top dependency order (docs/architecture.md):
#   reconplan_core      util, config, plugin, geometry, camera, scene, engine, airspace, optimize,
#                       tour interfaces: everything plugins may use. Links no plugin dependency
#                       (no Embree, CUDA, OMPL or NLopt).
#   reconplan_<module>  higher modules with their own CMakeLists.txt (proxy, planning, trajectory,
#                       mission, benchmark, pipeline), each a shared library on top of the core.
#   reconplan           the CLI (core/reconplan/cli), linking all of them.
# Sources of the core modules are globbed; files ending in _test.cpp are excluded.
set(RECONPLAN_CORE_MODULES util config plugin geometry camera scene engine airspace optimize tour io plot)
set(RECONPLAN_CORE_SOURCES "")
foreach(_module IN LISTS RECONPLAN_CORE_MODULES)
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/reconplan/${_module}/*.cpp")
  list(APPEND RECONPLAN_CORE_SOURCES ${_srcs})
endforeach()
list(FILTER RECONPLAN_CORE_SOURCES EXCLUDE REGEX "_test\\.cpp$")

configure_file(reconplan/version.h.in "${CMAKE_CURRENT_BINARY_DIR}/generated/reconplan/version.h" @ONLY)

add_library(reconplan_core SHARED ${RECONPLAN_CORE_SOURCES})

# --- Embedded default config (owner: infra) -------------------------------------------------------
# configs/default.yaml is compiled into the core as a byte array (reconplan::default_config()), so
# that `reconplan plan` needs no input file. The .cpp is regenerated at build time whenever the
# YAML changes, by a tiny CMake script written here (bytes → hex, so any content is safe).
set(_embed_yaml "${PROJECT_SOURCE_DIR}/configs/default.yaml")
set(_embed_cpp "${CMAKE_CURRENT_BINARY_DIR}/generated/default_config_data.cpp")
set(_embed_script "${CMAKE_CURRENT_BINARY_DIR}/generated/embed_default_config.cmake")
file(CONFIGURE OUTPUT "${_embed_script}" @ONLY CONTENT [==[
file(READ "${INPUT}" hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
file(WRITE "${OUTPUT}" "// Generated from configs/default.yaml by core/CMakeLists.txt; do not edit.\n"
  "namespace reconplan::detail {\nextern const unsigned char kEmbeddedDefaultConfig[];\n"
  "const unsigned char kEmbeddedDefaultConfig[] = {${bytes} 0x00};\n}\n")
]==])
add_custom_command(OUTPUT "${_embed_cpp}"
  COMMAND "${CMAKE_COMMAND}" "-DINPUT=${_embed_yaml}" "-DOUTPUT=${_embed_cpp}" -P "${_embed_script}"
  DEPENDS "${_embed_yaml}" "${_embed_script}"
  COMMENT "Embedding configs/default.yaml")
target_sources(reconplan_core PRIVATE "${_embed_cpp}")
# --- end of embedded default config ---------------------------------------------------------------
target_include_directories(reconplan_core PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>"
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>")
target_compile_definitions(reconplan_core PUBLIC BOOST_DLL_USE_STD_FS
  PRIVATE RECONPLAN_PLUGIN_SUBDIR="${RECONPLAN_PLUGIN_SUBDIR}"
          RECONPLAN_CONFIG_SUBDIR="${RECONPLAN_CONFIG_SUBDIR}")
target_link_libraries(reconplan_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog yaml-cpp TBB::tbb Threads::Threads
         Boost::headers
  PRIVATE ${CMAKE_DL_LIBS} reconplan_warnings reconplan_werror)
set_target_properties(reconplan_core PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
install(TARGETS reconplan_core LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")

# reconplan_add_module(NAME <module> [LIBS <targets...>]): the shared library reconplan_<module>
# from core/reconplan/<module>/*.cpp (without *_test.cpp), on top of reconplan_core.
function(reconplan_add_module)
  cmake_parse_arguments(M "" "NAME" "LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  list(FILTER _srcs EXCLUDE REGEX "_test\\.cpp$")
  add_library(reconplan_${M_NAME} SHARED ${_srcs})
  target_link_libraries(reconplan_${M_NAME} PUBLIC reconplan_core ${M_LIBS} PRIVATE reconplan_warnings reconplan_werror ${M_PRIVATE_LIBS})
  set_target_properties(reconplan_${M_NAME} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  install(TARGETS reconplan_${M_NAME} LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
  set_property(GLOBAL APPEND PROPERTY RECONPLAN_MODULE_TARGETS reconplan_${M_NAME})
endfunction()

set(RECONPLAN_UPPER_MODULES proxy planning trajectory mission benchmark pipeline report)
foreach(_module IN LISTS RECONPLAN_UPPER_MODULES)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/reconplan/${_module}/CMakeLists.txt")
    add_subdirectory(reconplan/${_module})
  endif()
endforeach()

file(GLOB RECONPLAN_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/reconplan/cli/*.cpp")
add_executable(reconplan ${RECONPLAN_CLI_SOURCES})
get_property(_module_targets GLOBAL PROPERTY RECONPLAN_MODULE_TARGETS)
target_link_libraries(reconplan PRIVATE reconplan_core ${_module_targets} CLI11::CLI11 reconplan_warnings reconplan_werror)
install(TARGETS reconplan RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
