#!/usr/bin/env bash
# The screenshots of docs/report.md: the default plan (a camera selected) and a georeferenced plan
# (Den Haag CityJSON declared in EPSG:7415, with a geofence) on the map and in 3D. Needs a build
# (build/bin/reconplan) and chromium. About two minutes on 2 cores.
#   bash tests/report/make_screenshots.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
reconplan="$(realpath "${1:-build}")/bin/reconplan"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

"$reconplan" plan -q -o "$work/default"
python3 tests/report/screenshot_report.py "$work/default/report.html" docs/images/report-default.png --click-view

cp tests/report/denhaag_georeferenced.yaml tests/report/denhaag_geofence.geojson "$work/"
python3 - "$work/denhaag_7415.city.json" <<'PY'
import json, sys
model = json.load(open("tests/data/cityjson/denhaag_subset.city.json"))
model.setdefault("metadata", {})["referenceSystem"] = "https://www.opengis.net/def/crs/EPSG/0/7415"
json.dump(model, open(sys.argv[1], "w"))
PY
(cd "$work" && "$reconplan" plan -q -c denhaag_georeferenced.yaml -o denhaag)
python3 tests/report/screenshot_report.py "$work/denhaag/report.html" docs/images/report-georeferenced-map.png --map
python3 tests/report/screenshot_report.py "$work/denhaag/report.html" docs/images/report-georeferenced-3d.png --click-view
echo "screenshots written to docs/images/"
