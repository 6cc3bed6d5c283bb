cmake_minimum_required(VERSION 3.25)
project(reconplan VERSION 0.1.0 DESCRIPTION "UAV photo-flight planning for urban 3D reconstruction" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RECONPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RECONPLAN_ENABLE_CUDA "Build the CUDA backend when nvcc is found" ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

# The build tree mirrors the install tree (bin/, lib/, lib/reconplan/plugins/, share/reconplan/configs)
# so that plugin discovery relative to the executable works identically in both.
set(RECONPLAN_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/reconplan/plugins")
set(RECONPLAN_CONFIG_SUBDIR "${CMAKE_INSTALL_DATADIR}/reconplan/configs")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(RECONPLAN_PLUGIN_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${RECONPLAN_PLUGIN_SUBDIR}")

# Relocatable run paths: executables find lib/ next to bin/, plugins find lib/ two levels up.
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

include(ReconplanDependencies)
include(ReconplanWarnings)
include(ReconplanPlugin)

# Before any add_subdirectory: plugins declare their tests in their own folders.
if(RECONPLAN_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(core)

# Every folder plugins/<kind>/<name>/ with a CMakeLists.txt is a plugin: adding one needs no edit here.
file(GLOB _plugin_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/plugins/*/*")
list(SORT _plugin_dirs)
foreach(_dir IN LISTS _plugin_dirs)
  if(EXISTS "${_dir}/CMakeLists.txt")
    add_subdirectory("${_dir}")
  endif()
endforeach()

# Benchmark programs (bench/<area>/), after the plugins they measure.
add_subdirectory(bench)

if(RECONPLAN_BUILD_TESTS)
  add_subdirectory(tests)
endif()

install(DIRECTORY configs/ DESTINATION "${RECONPLAN_CONFIG_SUBDIR}" FILES_MATCHING PATTERN "*.yaml")
