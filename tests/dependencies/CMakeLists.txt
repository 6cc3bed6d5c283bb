# The module dependency rule (scripts/check-dependencies.py, the table in docs/architecture.md):
# it passes on the tree and fails on violations planted in a copy of it.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "dependency-rule tests: no python3, skipped")
  return()
endif()
add_test(NAME dependencies.CheckDependencies
         COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/check_dependencies_test.py")
set_tests_properties(dependencies.CheckDependencies PROPERTIES
  TIMEOUT 120 ENVIRONMENT "RECONPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
