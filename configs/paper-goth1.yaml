# The paper's reference setting on a scene of goth1's size (§6, Table 1): goth1-like (110 x 110 m,
# five buildings up to 46.5 m), 25 samples/m², d_max = 50 m, an initial nadir grid at 25 m with
# about 570 views, optimized by the per-view simplex until converged (on a GPU: add --set backend.plugin=cuda, docs/gpu.md).
#   reconplan plan -c configs/paper-goth1.yaml
base: default.yaml
output_dir: out/paper-goth1

scene:
  preset: goth1-like

initial_views:
  pattern: nadir_grid
  altitude_m: 25
  forward_overlap: 0.68       # ~570 views over goth1-like, as the paper's 569
  side_overlap: 0.7

optimizer:
  plugin: simplex
  max_iterations: 0           # until converged (default.yaml stops at 5,000 iterations, far short of it here)
  # A cap, far enough to converge on two cores: on the 2-core development machine (2026-12-18, before
  # the -17 % engine changes of that day) 98 % after 9 min and 98.95 % at 14 min, not yet converged.
  max_time_s: 1800
