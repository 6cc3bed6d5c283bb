# Backend plugin `cuda` (design in cuda_backend.h, usage in docs/gpu.md). Without nvcc only the
# plugin shell builds: it loads, lists its parameters, and setup() explains how to get CUDA.
reconplan_add_plugin(KIND backend NAME cuda
  SOURCES cuda_backend.cpp bvh_layout.cpp sample_clusters.cpp
  CUDA_SOURCES cuda_check.cpp device_status.cpp device_scene.cpp visibility_pass.cpp orientation_tables.cpp
               visibility_kernels.cu engine_kernels.cu orientation_kernels.cu
  TESTS tests/bvh_layout_test.cpp tests/cuda_backend_test.cpp)

# Eigen is host-only in this plugin: it must not compile its CUDA half-precision support under nvcc.
target_compile_definitions(reconplan_backend_cuda_obj PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:EIGEN_NO_CUDA>)

# The parity tests load the cpu backend and the smith2018 heuristic from the build tree.
if(TARGET test_backend_cuda)
  add_dependencies(test_backend_cuda reconplan_backend_cpu reconplan_heuristic_smith2018)
endif()
