reconplan_add_test(NAME mission SOURCES mission_formats_test.cpp plan_missions_test.cpp mission_sequencing_test.cpp
                   mission_gimbal_test.cpp LIBS reconplan_mission)
target_include_directories(test_mission PRIVATE "${PROJECT_SOURCE_DIR}/tests")
