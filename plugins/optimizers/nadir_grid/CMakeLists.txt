# Baseline: the nadir grid of the flight-planning apps (no optimization). Tests: greedy_nbv's
# baseline test covers all three baseline plugins through the registry.
reconplan_add_plugin(KIND optimizer NAME nadir_grid
  SOURCES nadir_grid_optimizer.cpp
  LIBS reconplan_planning)
