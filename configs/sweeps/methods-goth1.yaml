# The paper's comparison on goth1-like (issue 8 figures): every method at the view count of the
# initial nadir grid (35 m, 70/70 overlaps; the baselines take the count from the initial
# network by default, nadir_grid gets the same grid parameters), one seed.
#   reconplan sweep configs/sweeps/methods-goth1.yaml -o out/sweep-goth1
# Axis values are passed as `--set optimizer=<value>`; a YAML flow map sets plugin parameters
# (quoted, so that the sweep file keeps it one string).
set:
  - scene.preset=goth1-like
  - sampling.density_per_m2=1        # low density: a comparison of methods on a 2-core machine
  - tour=none                        # the tour does not change the reconstructability figures
  - initial_views.altitude_m=35
  - initial_views.forward_overlap=0.7
  - initial_views.side_overlap=0.7
axes:
  optimizer:
    - "{plugin: nadir_grid, altitude_m: 35, forward_overlap: 0.7, side_overlap: 0.7}"
    - "{plugin: oblique_grid, altitude_m: 35}"
    - "{plugin: greedy_nbv, max_candidates: 1000}"
    - "{plugin: simplex, max_time_s: 150}"
    - "{plugin: nlopt, max_time_s: 150}"
seeds: [1]
parallel: 1
