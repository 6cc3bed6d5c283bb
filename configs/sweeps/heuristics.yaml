# Ablation: heuristic × optimizer × view count (the initial nadir grid's altitude sets the count),
# on the small default scene so that it runs in minutes.
#   reconplan sweep configs/sweeps/heuristics.yaml -j 2 -o out/sweep-heuristics
set:
  - scene.preset=town-small
  - sampling.density_per_m2=4
  - tour=none
axes:
  heuristic: [smith2018, furukawa2010]
  optimizer: [simplex, nlopt, nadir_grid, oblique_grid]
  initial_views.altitude_m: [20, 30, 40]
seeds: [1, 2]
parallel: 2
