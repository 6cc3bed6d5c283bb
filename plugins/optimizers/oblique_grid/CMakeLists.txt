# Baseline: the oblique grid of paper Fig. 11 (no optimization). Tested with greedy_nbv's tests.
reconplan_add_plugin(KIND optimizer NAME oblique_grid
  SOURCES oblique_grid_optimizer.cpp
  LIBS reconplan_planning)
