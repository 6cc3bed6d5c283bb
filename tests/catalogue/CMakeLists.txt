# The bad-input catalogue (catalogue.py): every case runs the real `reconplan` binary and checks
# its exit code and its one error line. One CTest test per group, so that groups run in parallel
# with `ctest -j`; the cases of a group run in parallel too.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "catalogue tests: no python3, skipped")
  return()
endif()
# The groups come from the catalogue itself, so a new group cannot be left out of CTest.
execute_process(COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/catalogue.py" --groups
                OUTPUT_VARIABLE _groups OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/catalogue.py")
foreach(_group IN LISTS _groups)
  add_test(NAME "catalogue.${_group}"
           COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/catalogue.py" "$<TARGET_FILE:reconplan>" ${_group})
  set_tests_properties("catalogue.${_group}" PROPERTIES TIMEOUT 300 LABELS catalogue)
endforeach()
add_test(NAME catalogue.interrupt
         COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/interrupt.py" "$<TARGET_FILE:reconplan>")
set_tests_properties(catalogue.interrupt PROPERTIES TIMEOUT 600 LABELS catalogue)
