"""Independent check of georeferenced mission files (issue 15).

Recomputes every position, height and heading a mission file holds from the local point it
stands for, with pyproj (PROJ through Python; no reconplan code), and compares:
latitude/longitude within 1 cm, heights within 2 cm, headings within 0.01 degrees.

The reference for a plan is built from what the test case says about the input (its CRS, local
origin and vertical datum), never from the georeference.json the program wrote.
"""
import csv
import json
import math
import os
import re
import xml.etree.ElementTree as ET

import pyproj

LATLON_TOL_M = 0.01
HEIGHT_TOL_M = 0.02
HEADING_TOL_DEG = 0.01
GEOD = pyproj.Geod(ellps="WGS84")


class Reference:
    """Local point -> (lat, lon, ellipsoidal h or None), orthometric height, true heading."""

    def __init__(self, case):
        self.case = case
        if case["kind"] == "tangent_plane":
            o = case["geodetic_origin"]
            pipeline = ("+proj=pipeline +step +inv +proj=topocentric +ellps=WGS84 +lat_0={lat} +lon_0={lon} +h_0={h} "
                        "+step +inv +proj=cart +ellps=WGS84 +step +proj=unitconvert +xy_in=rad +xy_out=deg").format(**o)
            self.to_wgs84 = pyproj.Transformer.from_pipeline(pipeline)
            self.origin = (0.0, 0.0, 0.0)
            self.ellipsoidal = True
            self.geoid = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:9707", always_xy=True)
            return
        self.origin = tuple(case["origin"])
        crs = pyproj.CRS(case["crs"])
        vertical = case.get("vertical", "EGM96")
        if crs.is_compound:
            source, horizontal = crs, crs.sub_crs_list[0]
        elif vertical == "ellipsoidal":
            source, horizontal = crs.to_3d(), crs
        else:
            source, horizontal = pyproj.CRS(case["crs"] + "+" + vertical.split(":")[1]), crs
        self.orthometric_is_z = crs.is_compound or vertical != "ellipsoidal"
        self.ellipsoidal = case.get("ellipsoidal_available", True)
        self.to_wgs84 = pyproj.Transformer.from_crs(source, "EPSG:4979", always_xy=True)
        # Without the vertical grid only latitude/longitude are defined: from the horizontal CRS.
        self.horizontal = pyproj.Transformer.from_crs(horizontal, "EPSG:4326", always_xy=True)
        self.geoid = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:9707", always_xy=True)

    def crs_point(self, p):
        return (p[0] + self.origin[0], p[1] + self.origin[1], p[2] + self.origin[2])

    def geodetic(self, p):
        x, y, z = self.crs_point(p)
        if not self.ellipsoidal:
            # The height goes in too: a datum shift through geocentric coordinates depends on it
            # (4 cm at 1500 m for CH1903+ -> WGS 84), and the input's height is the best there is.
            lon, lat, _ = self.horizontal.transform(x, y, z)
            return lat, lon, None
        lon, lat, h = self.to_wgs84.transform(x, y, z)
        return lat, lon, h

    def orthometric(self, p):
        if self.case["kind"] == "crs" and self.orthometric_is_z:
            return self.crs_point(p)[2]
        lat, lon, h = self.geodetic(p)
        return self.geoid.transform(lon, lat, h)[2]

    def heading(self, p, yaw_deg):
        s, c = math.sin(math.radians(yaw_deg)), math.cos(math.radians(yaw_deg))
        a = self.geodetic((p[0] - 0.5 * s, p[1] - 0.5 * c, p[2]))
        b = self.geodetic((p[0] + 0.5 * s, p[1] + 0.5 * c, p[2]))
        forward, back, _ = GEOD.inv(a[1], a[0], b[1], b[0])
        return forward % 360.0


class Report:
    """The largest deviations seen, and every one over its tolerance."""

    def __init__(self, name):
        self.name, self.failures, self.counts = name, [], 0
        self.max = {"latlon_m": 0.0, "height_m": 0.0, "heading_deg": 0.0}
        self.max_distance_m = 0.0

    def _check(self, key, value, tol, what):
        self.max[key] = max(self.max[key], value)
        if not value <= tol:
            self.failures.append(f"{what}: {key} off by {value:.6g} (tolerance {tol})")

    def latlon(self, lat, lon, ref_lat, ref_lon, what):
        self.counts += 1
        _, _, d = GEOD.inv(lon, lat, ref_lon, ref_lat)
        self._check("latlon_m", d, LATLON_TOL_M, what)

    def height(self, value, ref, what):
        self._check("height_m", abs(value - ref), HEIGHT_TOL_M, what)

    def heading(self, value, ref, what):
        self._check("heading_deg", abs((value - ref + 180.0) % 360.0 - 180.0), HEADING_TOL_DEG, what)

    def require(self, condition, what):
        if not condition:
            self.failures.append(what)


def load_plan(plan_dir):
    with open(os.path.join(plan_dir, "trajectory.json")) as f:
        trajectory = json.load(f)
    with open(os.path.join(plan_dir, "views.json")) as f:
        views = json.load(f)["views"]
    return trajectory, views


def check_outputs(out_dir, trajectory, views, ref, report, expect_geojson=True):
    """Every lat/lon format in out_dir against the reference."""
    home = trajectory["home"]
    ground = (home[0], home[1], trajectory.get("home_ground_z", home[2]))
    ground_amsl = ref.orthometric(ground)
    for name in ("georeference.json", "colmap/georeference.json"):
        report.require(os.path.exists(os.path.join(out_dir, name)), f"{name} missing")
    for f_index, flight in enumerate(trajectory["flights"]):
        waypoints = flight["waypoints"]
        inner = waypoints[1:-1]
        for w in waypoints:
            report.max_distance_m = max(report.max_distance_m, math.hypot(w["position"][0], w["position"][1]))
        for flavour in ("px4", "ardupilot"):
            path = os.path.join(out_dir, "qgc", f"flight_{f_index + 1:02d}.{flavour}.plan")
            report.require(os.path.exists(path), f"{path} missing")
            if os.path.exists(path):
                check_qgc(path, flavour, inner, ground, ground_amsl, ref, report)
        check_litchi(out_dir, f_index, inner, ground_amsl, ref, report)
    check_kml(os.path.join(out_dir, "mission.kml"), trajectory, views, ref, report)
    geojson = os.path.join(out_dir, "mission.geojson")
    if expect_geojson:
        report.require(os.path.exists(geojson), "mission.geojson missing")
        if os.path.exists(geojson):
            check_geojson(geojson, trajectory, views, ref, report)
    else:
        report.require(not os.path.exists(geojson), "mission.geojson written although ellipsoidal heights are unknown")
    check_views_csv(os.path.join(out_dir, "views.csv"), views, ref, report)


def check_qgc(path, flavour, inner, ground, ground_amsl, ref, report):
    with open(path) as f:
        plan = json.load(f)
    mission = plan["mission"]
    home = mission["plannedHomePosition"]
    lat, lon, _ = ref.geodetic(ground)
    report.latlon(home[0], home[1], lat, lon, f"{path} plannedHomePosition")
    report.height(home[2], ground_amsl, f"{path} plannedHomePosition AMSL")
    items = mission["items"]
    # ArduPilot holds at a view on a second NAV_WAYPOINT at the same place, after the capture (2000).
    stays = [i for i, item in enumerate(items)
             if flavour != "px4" and item["command"] == 16 and i > 0 and items[i - 1]["command"] == 2000]
    nav = [i for i, item in enumerate(items) if item["command"] == 16 and i not in stays]
    report.require(len(nav) == len(inner), f"{path}: {len(nav)} NAV_WAYPOINTs for {len(inner)} waypoints")
    for i in stays:
        approach = max(j for j in nav if j < i)
        report.require(items[i]["params"][4:7] == items[approach]["params"][4:7],
                       f"{path}: the hold at item {i} is not at its view's waypoint")
    for k, (i, w) in enumerate(zip(nav, inner)):
        p, params = w["position"], items[i]["params"]
        lat, lon, _ = ref.geodetic(p)
        what = f"{path} waypoint {k}"
        report.latlon(params[4], params[5], lat, lon, what)
        report.height(params[6], ref.orthometric(p) - ground_amsl, what + " altitude above take-off")
        if w["kind"] != "view":
            continue
        true = ref.heading(p, w["yaw_deg"])
        if flavour == "px4":
            report.heading(params[3], true, what + " yaw")
        else:  # the CONDITION_YAW that follows
            yaw = next((it for it in items[i + 1:] if it["command"] == 115), None)
            report.require(yaw is not None, what + ": no CONDITION_YAW")
            if yaw is not None:
                report.heading(yaw["params"][0], true, what + " CONDITION_YAW")


def check_litchi(out_dir, f_index, inner, ground_amsl, ref, report):
    directory = os.path.join(out_dir, "litchi")
    names = sorted(n for n in os.listdir(directory) if re.match(rf"flight_{f_index + 1:02d}(_part\d+)?\.csv$", n)) \
        if os.path.isdir(directory) else []
    report.require(names, f"no Litchi CSV for flight {f_index + 1}")
    rows = []
    for name in names:
        with open(os.path.join(directory, name)) as f:
            rows += list(csv.DictReader(f))
    report.require(len(rows) == len(inner), f"Litchi: {len(rows)} rows for {len(inner)} waypoints")
    for k, (row, w) in enumerate(zip(rows, inner)):
        p = w["position"]
        lat, lon, _ = ref.geodetic(p)
        what = f"Litchi flight {f_index + 1} row {k}"
        report.latlon(float(row["latitude"]), float(row["longitude"]), lat, lon, what)
        report.height(float(row["altitude(m)"]), ref.orthometric(p) - ground_amsl, what + " altitude")
        report.heading(float(row["heading(deg)"]), ref.heading(p, w["yaw_deg"]), what + " heading")


def kml_triples(element):
    return [tuple(float(v) for v in t.split(",")) for t in element.text.split()]


def check_kml(path, trajectory, views, ref, report):
    report.require(os.path.exists(path), "mission.kml missing")
    if not os.path.exists(path):
        return
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    root = ET.parse(path).getroot()
    for mode in root.iterfind(".//k:altitudeMode", ns):
        report.require(mode.text == "absolute", f"KML altitudeMode {mode.text}")
    lines = root.findall(".//k:LineString/k:coordinates", ns)
    report.require(len(lines) == len(trajectory["flights"]), "KML: one LineString per flight")
    for flight, line in zip(trajectory["flights"], lines):
        for (lon, lat, h), w in zip(kml_triples(line), flight["waypoints"]):
            rlat, rlon, _ = ref.geodetic(w["position"])
            report.latlon(lat, lon, rlat, rlon, "KML path")
            report.height(h, ref.orthometric(w["position"]), "KML path height (orthometric)")
    points = root.findall(".//k:Point/k:coordinates", ns)
    names = [p.text for p in root.findall(".//k:Folder/k:Placemark/k:name", ns)]
    for point, name in zip(points, names):
        v = views[int(name.split()[-1])]
        p = (v["x"], v["y"], v["z"])
        (lon, lat, h), = kml_triples(point)
        rlat, rlon, _ = ref.geodetic(p)
        report.latlon(lat, lon, rlat, rlon, f"KML {name}")
        report.height(h, ref.orthometric(p), f"KML {name} height")


def check_geojson(path, trajectory, views, ref, report):
    with open(path) as f:
        doc = json.load(f)
    lines = [ft for ft in doc["features"] if ft["geometry"]["type"] == "LineString"]
    for flight, line in zip(trajectory["flights"], lines):
        for (lon, lat, h), w in zip(line["geometry"]["coordinates"], flight["waypoints"]):
            rlat, rlon, rh = ref.geodetic(w["position"])
            report.latlon(lat, lon, rlat, rlon, "GeoJSON path")
            report.height(h, rh, "GeoJSON path height (ellipsoidal)")
    for ft in doc["features"]:
        if ft["geometry"]["type"] != "Point":
            continue
        v = views[ft["properties"]["view"]]
        p = (v["x"], v["y"], v["z"])
        lon, lat, h = ft["geometry"]["coordinates"]
        rlat, rlon, rh = ref.geodetic(p)
        report.latlon(lat, lon, rlat, rlon, "GeoJSON camera")
        report.height(h, rh, "GeoJSON camera height")
        report.heading(ft["properties"]["yaw_deg"], ref.heading(p, v["yaw_deg"]), "GeoJSON camera yaw")


def check_views_csv(path, views, ref, report):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    report.require(len(rows) == len(views), "views.csv: one row per view")
    for row in rows:
        p = (float(row["x"]), float(row["y"]), float(row["z"]))
        lat, lon, h = ref.geodetic(p)
        report.latlon(float(row["latitude_deg"]), float(row["longitude_deg"]), lat, lon, "views.csv")
        report.height(float(row["height_amsl_m"]), ref.orthometric(p), "views.csv height_amsl_m")
        if h is None:
            report.require(row["height_m"] == "", "views.csv: an ellipsoidal height without the grid")
        else:
            report.height(float(row["height_m"]), h, "views.csv height_m")
        report.heading(float(row["heading_deg"]), ref.heading(p, float(row["yaw_deg"])), "views.csv heading_deg")
