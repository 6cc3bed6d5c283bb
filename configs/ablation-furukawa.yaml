# Ablation of the parallax model (paper Fig. 4): the Furukawa et al. 2010 (CMVS) weighting in place
# of w1·w3, everything else as in the default plan.
#   reconplan plan -c configs/ablation-furukawa.yaml
base: default.yaml
output_dir: out/ablation-furukawa

heuristic:
  plugin: furukawa2010
  max_distance_m: 50
