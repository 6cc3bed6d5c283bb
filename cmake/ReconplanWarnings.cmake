# Warnings on for all project code (not for third-party headers, which are SYSTEM includes).
add_library(reconplan_warnings INTERFACE)
target_compile_options(reconplan_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor -Wno-unused-parameter>)

# RECONPLAN_WERROR (CI turns it on, scripts/test.sh): the warnings above are errors in the core and
# its module libraries and the CLI (core/, linked with reconplan_werror by core/CMakeLists.txt).
# C++ only: nvcc's CUDA sources and third-party code are not affected, nor are plugins and tests.
option(RECONPLAN_WERROR "Treat compiler warnings in core/ as errors" OFF)
add_library(reconplan_werror INTERFACE)
if(RECONPLAN_WERROR)
  target_compile_options(reconplan_werror INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
endif()
