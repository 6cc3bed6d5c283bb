reconplan_add_plugin(KIND heuristic NAME smith2018
  SOURCES smith2018.cpp
  CUDA_SOURCES smith2018_device.cu
  TESTS smith2018_test.cpp)
# CMake 3.25 knows no C++20 flag for nvcc (CMAKE_CUDA_STANDARD 20 fails at generate time); the
# kernels need only C++17.
if(RECONPLAN_HAVE_CUDA)
  foreach(_t reconplan_heuristic_smith2018_obj reconplan_heuristic_smith2018 test_heuristic_smith2018)
    if(TARGET ${_t})
      set_target_properties(${_t} PROPERTIES CUDA_STANDARD 17)
    endif()
  endforeach()
endif()
