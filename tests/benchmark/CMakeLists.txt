# Tests of the benchmark module (issue 8).
#   test_benchmark        alignment, metrics, renderer, PNG, sweep plans: fast, no executable needed
#                         (the renderer test loads the cpu backend and smith2018 plugins)
#   test_benchmark_sweep  a tiny sweep through the reconplan executable (needs the whole CLI)
if(NOT TARGET reconplan_benchmark)
  return()
endif()
find_package(ZLIB REQUIRED)
reconplan_add_test(NAME benchmark
  SOURCES alignment_test.cpp colmap_model_test.cpp metrics_test.cpp renderer_test.cpp png_writer_test.cpp sweep_plan_test.cpp
  LIBS reconplan_benchmark)
target_link_libraries(test_benchmark PRIVATE ZLIB::ZLIB)
foreach(_plugin reconplan_backend_cpu reconplan_heuristic_smith2018)
  if(TARGET ${_plugin})
    add_dependencies(test_benchmark ${_plugin})
  endif()
endforeach()

reconplan_add_test(NAME benchmark_sweep SOURCES sweep_test.cpp LIBS reconplan_benchmark)
target_compile_definitions(test_benchmark_sweep PRIVATE RECONPLAN_EXECUTABLE="$<TARGET_FILE:reconplan>")
add_dependencies(test_benchmark_sweep reconplan)
foreach(_plugin reconplan_backend_cpu reconplan_heuristic_smith2018 reconplan_optimizer_nadir_grid
                reconplan_optimizer_oblique_grid)
  if(TARGET ${_plugin})
    add_dependencies(test_benchmark_sweep ${_plugin})
  endif()
endforeach()
