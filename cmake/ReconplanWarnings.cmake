# Warnings on for all project code (not for third-party headers, which are SYSTEM includes).
add_library(reconplan_warnings INTERFACE)
target_compile_options(reconplan_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor -Wno-unused-parameter>)
