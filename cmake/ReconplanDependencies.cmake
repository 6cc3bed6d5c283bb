# All dependencies come from Debian 12 packages (scripts/install-deps.sh). Nothing is downloaded.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.74 REQUIRED)            # Boost.DLL is header-only; we use it with std::filesystem
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(embree 3 REQUIRED)
find_package(NLopt REQUIRED)
find_package(ompl REQUIRED)
find_package(PROJ 9 CONFIG REQUIRED)      # libproj-dev: georeferenced missions (core/reconplan/mission)
# OMPL's config names its Boost libraries by absolute path without checking them; a missing one
# would surface only at link time as "No rule to make target". Say which package provides it.
foreach(ompl_dependency IN LISTS OMPL_LIBRARIES)
  if(IS_ABSOLUTE "${ompl_dependency}" AND NOT EXISTS "${ompl_dependency}")
    get_filename_component(ompl_dependency_name "${ompl_dependency}" NAME_WE)
    string(REPLACE "_" "-" ompl_dependency_package "${ompl_dependency_name}")
    message(FATAL_ERROR "OMPL needs ${ompl_dependency}, which is not installed. "
      "Install it with: sudo apt-get install ${ompl_dependency_package}-dev "
      "(or run scripts/install-deps.sh)")
  endif()
endforeach()
if(RECONPLAN_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

# CUDA is optional: the cuda backend builds wherever nvcc is found, nothing else needs it.
set(RECONPLAN_HAVE_CUDA OFF)
if(RECONPLAN_ENABLE_CUDA)
  if(NOT CMAKE_CUDA_COMPILER AND EXISTS "/usr/local/cuda/bin/nvcc")
    set(CMAKE_CUDA_COMPILER "/usr/local/cuda/bin/nvcc")
  endif()
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    # Before enable_language: CMake would otherwise pick nvcc's default (sm_75 only). sm_90 machine
    # code for H100/H200 plus compute_75 PTX that any newer driver can JIT.
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES "90-real;75-virtual")
    endif()
    enable_language(CUDA)
    find_package(CUDAToolkit REQUIRED)
    set(RECONPLAN_HAVE_CUDA ON)
    # CMake 3.25 knows no C++20 flag for nvcc (CUDA_STANDARD 20 fails at generate time), so device
    # code is C++17: headers shared with .cu files (engine/*.h, heuristic math) must stay C++17.
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    message(STATUS "reconplan: CUDA found (${CMAKE_CUDA_COMPILER}), building CUDA code for ${CMAKE_CUDA_ARCHITECTURES}")
  else()
    message(STATUS "reconplan: nvcc not found, the cuda backend is not built")
  endif()
endif()
