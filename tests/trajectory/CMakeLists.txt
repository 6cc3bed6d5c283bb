reconplan_add_test(NAME trajectory SOURCES bspline_test.cpp trajectory_test.cpp flights_test.cpp
                   LIBS reconplan_trajectory)
target_include_directories(test_trajectory PRIVATE "${PROJECT_SOURCE_DIR}/tests")
