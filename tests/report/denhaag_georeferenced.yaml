# A georeferenced plan for the report's screenshot: Den Haag buildings (CityJSON, declared
# RD New + NAP, EPSG:7415) inside a geofence with one excluded corner. Planned by
# tests/report/make_screenshots.sh, which writes denhaag_7415.city.json next to a copy of this file
# (tests/data/cityjson/denhaag_subset.city.json with the referenceSystem added).
proxy:
  source: cityjson
  path: denhaag_7415.city.json
airspace:
  model: height_map
  geofence_file: denhaag_geofence.geojson
optimizer:
  max_time_s: 5
initial_views:
  altitude_m: 45
  forward_overlap: 0.7
  side_overlap: 0.7
sampling:
  density_per_m2: 10
