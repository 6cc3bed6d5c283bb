reconplan_add_plugin(KIND backend NAME cpu
  SOURCES cpu_backend.cpp cpu_microbenchmark.cpp embree_scene.cpp observation_store.cpp
  LIBS embree TBB::tbb
  TESTS cpu_backend_test.cpp cpu_orientation_test.cpp observation_store_test.cpp)
