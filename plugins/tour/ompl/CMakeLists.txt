# OMPL 1.5 (find_package(ompl) in cmake/ReconplanDependencies.cmake) provides variables, no target.
reconplan_add_plugin(KIND tour NAME ompl
  SOURCES ompl_tour.cpp leg_planner.cpp
  TESTS ompl_tour_test.cpp
  TEST_LIBS reconplan_trajectory)
target_include_directories(reconplan_tour_ompl_obj SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(reconplan_tour_ompl_obj PUBLIC ${OMPL_LIBRARIES})
if(TARGET test_tour_ompl)
  target_include_directories(test_tour_ompl PRIVATE "${PROJECT_SOURCE_DIR}/tests")
endif()
