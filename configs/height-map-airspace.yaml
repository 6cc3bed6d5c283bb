# The safe airspace of §4.1: the proxy's height map dilated by a ball of radius min_distance_m
# (instead of the distance to the proxy mesh), below a ceiling above ground.
#   reconplan plan -c configs/height-map-airspace.yaml
base: default.yaml
output_dir: out/height-map-airspace

airspace:
  model: height_map
  min_distance_m: 2.5
  ceiling_above_ground_m: 120
