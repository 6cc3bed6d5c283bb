# reconplan_benchmark (issue 8): what scores a flight plan beyond the planner's own figures —
# the renderer (procedural noise
# texture, PNG), the reconstruction evaluation (Helmert + ICP alignment, accuracy, completeness,
# tables) and the ablation sweep runner.
find_package(ZLIB REQUIRED)
reconplan_add_module(NAME benchmark LIBS reconplan_planning reconplan_mission PRIVATE_LIBS ZLIB::ZLIB)
