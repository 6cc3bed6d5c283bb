# The plan report (issue 18): unit tests of the writer's parts, and the page itself in headless
# chromium (report_browser_test.py; exit code 77 = skipped where chromium is missing).
reconplan_add_test(NAME report SOURCES report_writer_test.cpp LIBS reconplan_report)

find_program(RECONPLAN_PYTHON3 python3)
if(RECONPLAN_PYTHON3)
  add_test(NAME report.browser.default_plan
    COMMAND "${RECONPLAN_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.py"
            --reconplan "$<TARGET_FILE:reconplan>" --workdir "${CMAKE_CURRENT_BINARY_DIR}/browser_default_plan")
  set_tests_properties(report.browser.default_plan PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "RECONPLAN_PLUGIN_PATH=")
else()
  message(STATUS "python3 not found: the report's browser test is not registered (bash scripts/install-deps.sh)")
endif()
