# Benchmark programs: they print and save figures, they are not tests (docs/gpu.md, docs/report.md).
# One folder per area; each links the libraries and loads the plugins it measures.
add_subdirectory(optimize)
add_subdirectory(tour)
if(RECONPLAN_HAVE_CUDA)
  add_subdirectory(cuda)
endif()
