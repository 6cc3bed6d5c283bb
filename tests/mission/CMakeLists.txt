reconplan_add_test(NAME mission SOURCES mission_formats_test.cpp plan_missions_test.cpp LIBS reconplan_mission)
target_include_directories(test_mission PRIVATE "${PROJECT_SOURCE_DIR}/tests")
