# The same scheduling as the paper's method with each view's position optimized by an NLopt
# derivative-free local algorithm instead of the downhill simplex.
#   reconplan plan -c configs/nlopt.yaml --set optimizer.algorithm=LN_BOBYQA
base: default.yaml
output_dir: out/nlopt

optimizer:
  plugin: nlopt
  algorithm: LN_SBPLX
  max_time_s: 30
