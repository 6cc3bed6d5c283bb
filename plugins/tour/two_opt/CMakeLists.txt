reconplan_add_plugin(KIND tour NAME two_opt
  SOURCES two_opt_tour.cpp
  TESTS two_opt_tour_test.cpp)
if(TARGET test_tour_two_opt)
  # The shared test fixtures (tests/tour/wall_airspace.h).
  target_include_directories(test_tour_two_opt PRIVATE "${PROJECT_SOURCE_DIR}/tests")
endif()
