# reconplan_tour_bench: figures of the tour plugins and the trajectory stage (not a test).
# Loads the two_opt and ompl plugins through the plugin registry, as the pipeline does.
add_executable(reconplan_tour_bench tour_bench.cpp)
target_link_libraries(reconplan_tour_bench PRIVATE reconplan_core reconplan_trajectory reconplan_warnings)
add_dependencies(reconplan_tour_bench reconplan_tour_two_opt reconplan_tour_ompl)
