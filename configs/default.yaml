# reconplan default configuration: the built-in `town-small` scene, the paper's camera (Sony
# NEX-7) and the paper's method (smith2018 heuristic, per-view downhill simplex, 2-opt tour).
# Every value here is a default: a config may set only what it changes (`base: default.yaml` is
# implied for files that do not name another base). `reconplan plugins NAME` lists a plugin's
# parameters. Units are in parameter names where they are not obvious.
seed: 1                       # every random choice derives from this
output_dir: out/default       # relative to the working directory

scene:
  preset: town-small          # built-in procedural scene (reconplan scene --list); or set `mesh:`
  seed: 1                     # seed of the procedural generator

proxy:                        # what the planner plans on (§4.1)
  source: nadir_capture       # height-map proxy of a simulated nadir flight over the scene;
                              # or mesh, point_cloud, dsm, cityjson with `path: FILE`

camera:
  preset: sony-nex7           # sony-nex7 (the paper's), dji-phantom4pro; fields below override
  # min_gimbal_pitch_deg: -90 # the preset's gimbal range (-90..+30) and rate (60 deg/s); mission
  # max_gimbal_pitch_deg: 30  # pitches are clamped to the range
  # gimbal_rate_deg_s: 60

sampling:
  density_per_m2: 25          # surface samples per m² of proxy (§4.3)

engine:                       # settings every backend shares (§4.2-4.3)
  h_max: 3                    # target reconstructability
  lambda: 1                   # extra cost of an unseen sample
  fov_margin_deg: 1           # FOV reduction during planning
  min_pitch_deg: -90          # gimbal range searched for orientations
  max_pitch_deg: 0
  histogram_subdivisions: 3   # icosahedron subdivisions of the spherical histograms
  orientation_resolution_deg: 2.5

heuristic:
  plugin: smith2018
  max_distance_m: 50          # d_max; 0 derives it from target_gsd_m and the camera

backend:
  plugin: cpu

airspace:
  model: min_distance         # min_distance (distance to the proxy) or height_map (§4.1 dilation)
  min_distance_m: 2.5         # minimum distance to any surface of the proxy
  ceiling_above_ground_m: 120 # common legal limit
  ceiling_above_takeoff_m: 0  # > 0: also at most this far above the take-off ground (0: no such limit)
  floor_above_ground_m: 2.5
  bounds_margin_m: 10         # how far the airspace extends beyond the scene's footprint
  ground_window_m: 50         # floor/ceiling are above the ground below the drone: the terrain with
                              # everything narrower than 2 x this removed (docs/real-world-inputs.md)

initial_views:
  pattern: nadir_grid         # nadir_grid, oblique_grid, uniform
  count: 0                    # 0: from the nadir grid of altitude and overlaps
  altitude_m: 25              # above ground
  forward_overlap: 0.8
  side_overlap: 0.8

optimizer:
  plugin: simplex
  # Until converged (town-small: about 800 view iterations, 15 s on 2 cores) or 5000 view
  # iterations: no time limit, so the plan does not depend on how busy the machine is.
  max_iterations: 5000
  max_time_s: 0               # a wall-time limit (s) makes the result depend on machine load

tour:
  plugin: two_opt

trajectory:
  sample_spacing_m: 0.5       # the path is checked against the airspace at this spacing

flights:
  max_flight_time_s: 480      # battery (8 minutes, §6.3)
  image_interval_s: 2
  vehicle: generic            # generic (5 m/s, 3 up, 2 down, 60 deg/s yaw), px4, ardupilot-copter
  # max_speed_mps: 5          # each of these, when given, overrides the preset's value
  # climb_speed_mps: 3
  # descent_speed_mps: 2
  # yaw_rate_deg_s: 60
  time_model: vehicle         # vehicle (speeds, climbs, turns, holds) or t1 (the paper's)
  waypoint_hold_s: 1          # settle: hover still at each view before the photo
  acceptance_radius_m: 0.5    # written on every mission waypoint
  home: auto                  # or [x, y, z] in ENU metres

mission:
  formats: all                # views, trajectory, QGroundControl, KML, GeoJSON, Litchi, COLMAP
  flavour: px4                # px4, ardupilot (QGroundControl plans)
  colmap_image_extension: .jpg  # photo file names in colmap/images.txt (DJI cameras write .JPG)
  vertical_datum: auto        # heights of a CRS without one: auto (EGM96, warned), ellipsoidal, egm96, EPSG:<code>
  # geodetic_origin: {lat: 47.3769, lon: 8.5417, h: 408}   # lat/lon for inputs without a CRS (built-in scenes)

plugins:
  paths: []                   # searched before RECONPLAN_PLUGIN_PATH and the install tree
