# A sweep that runs in seconds (the sweep test's shape): baselines on town-small at two altitudes.
#   reconplan sweep configs/sweeps/tiny.yaml -o out/sweep-tiny
set:
  - scene.preset=town-small
  - sampling.density_per_m2=0.5
  - tour=none
axes:
  optimizer: [nadir_grid, oblique_grid]
  initial_views.altitude_m: [25, 40]
seeds: [1]
parallel: 2
