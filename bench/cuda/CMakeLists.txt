# Standalone check and benchmark of the cuda backend's BVH and visibility kernels (not a test);
# device_run.sh runs it with the plugin's tests and plans on a GPU machine (docs/gpu.md).
add_executable(reconplan_cuda_ray_bench ray_bench.cpp)
target_link_libraries(reconplan_cuda_ray_bench PRIVATE reconplan_backend_cuda_obj reconplan_warnings)
install(TARGETS reconplan_cuda_ray_bench RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
