reconplan_add_plugin(KIND heuristic NAME furukawa2010
  SOURCES furukawa2010.cpp
  CUDA_SOURCES furukawa2010_device.cu
  TESTS furukawa2010_test.cpp)
# CMake 3.25 knows no C++20 flag for nvcc (CMAKE_CUDA_STANDARD 20 fails at generate time); the
# kernels need only C++17.
if(RECONPLAN_HAVE_CUDA)
  foreach(_t reconplan_heuristic_furukawa2010_obj reconplan_heuristic_furukawa2010 test_heuristic_furukawa2010)
    if(TARGET ${_t})
      set_target_properties(${_t} PROPERTIES CUDA_STANDARD 17)
    endif()
  endforeach()
endif()
