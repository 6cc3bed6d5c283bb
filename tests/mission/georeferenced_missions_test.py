#!/usr/bin/env python3
"""Georeferenced missions, checked against pyproj (issue 15); run by ctest.

  georeferenced_missions_test.py RECONPLAN_EXECUTABLE [export|plan]

export: a synthetic plan whose views reach 10 km from the local origin, in several CRSs (UTM 31N
        at 7.5 E, far from its central meridian; UTM 40S with northings of 5e6 m; Swiss LV95; RD
        New + NAP; a tangent plane), written with `reconplan export` and checked file by file.
plan:   `reconplan plan` on GDAL-written GeoTIFF DSMs (UTM 31N at 7.5 E; LV95 + LN02) and on the
        CityJSON sample with a referenceSystem (EPSG:7415), no origin given: every lat/lon format
        (GeoJSON only where ellipsoidal heights are known) and georeference.json are written by
        default, and checked.
Skips (exit 77) with a message if pyproj or GDAL's Python bindings are missing.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

try:
    import pyproj  # noqa: F401
except ImportError:
    print("SKIP: python3-pyproj is not installed (apt-get install python3-pyproj)")
    sys.exit(77)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import georeference_check as check  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def utm_origin(crs, lon, lat):
    """A local origin at (lon, lat), rounded to whole metres as reconplan's readers round it."""
    x, y = pyproj.Transformer.from_crs("EPSG:4326", crs, always_xy=True).transform(lon, lat)
    return [round(x), round(y), 0.0]


# Each case: how the input is georeferenced, and what the reference (pyproj) must do with it.
CASES = [
    {"name": "utm31n_7.5E_egm96_default", "kind": "crs", "crs": "EPSG:32631", "vertical_option": "auto",
     "vertical": "EPSG:5773", "origin": utm_origin("EPSG:32631", 7.5, 47.0), "ground": 480.0},
    {"name": "utm40s_ellipsoidal", "kind": "crs", "crs": "EPSG:32740", "vertical_option": "ellipsoidal",
     "vertical": "ellipsoidal", "origin": utm_origin("EPSG:32740", 54.2, -45.0), "ground": 35.0},
    {"name": "lv95_egm96_default", "kind": "crs", "crs": "EPSG:2056", "vertical_option": "auto",
     "vertical": "EPSG:5773", "origin": utm_origin("EPSG:2056", 7.05, 46.25), "ground": 1500.0},
    # LN02 heights need the Swiss geoid grid (not in Debian's proj-data): no GeoJSON, and
    # latitude/longitude from the horizontal transformation alone.
    {"name": "lv95_ln02_without_grid", "kind": "crs", "crs": "EPSG:2056", "vertical_option": "EPSG:5728",
     "vertical": "EPSG:5728", "origin": utm_origin("EPSG:2056", 7.05, 46.25), "ground": 1500.0,
     "ellipsoidal_available": False},
    {"name": "rd_nap_7415_without_grid", "kind": "crs", "crs": "EPSG:7415", "vertical_option": "auto",
     "origin": [81000.0, 455000.0, 0.0], "ground": 1.0, "ellipsoidal_available": False, "grid_hint": "nlgeo2018"},
    # The user answers the EGM96 warning: re-exported with the heights declared ellipsoidal.
    {"name": "utm31n_reexported_ellipsoidal", "kind": "crs", "crs": "EPSG:32631", "vertical_option": "auto",
     "export_set": ["mission.vertical_datum=ellipsoidal"], "vertical": "ellipsoidal",
     "origin": utm_origin("EPSG:32631", 7.5, 47.0), "ground": 480.0},
    {"name": "tangent_plane", "kind": "tangent_plane", "vertical_option": "auto",
     "geodetic_origin": {"lat": 47.3769, "lon": 8.5417, "h": 408.0}, "ground": 0.0},
]


def synthetic_plan(ground):
    """Views at 100 m, 3 km and 10 km from the origin in eight directions, one flight."""
    views, waypoints = [], []
    home = [30.0, -20.0, ground + 2.0]
    waypoints.append({"kind": "home", "position": home, "yaw_deg": 0.0, "pitch_deg": 0.0, "view": -1})
    waypoints.append({"kind": "path", "position": [30.0, -20.0, ground + 60.0], "yaw_deg": 0.0, "pitch_deg": 0.0,
                      "view": -1})
    for k, distance in enumerate([100.0, 3000.0, 10000.0]):
        for d in range(8):
            angle = math.radians(45.0 * d + 10.0 * k)
            p = [distance * math.sin(angle), distance * math.cos(angle), ground + 40.0 + 10.0 * d]
            yaw = (37.0 * (len(views) + 1)) % 360.0 - 180.0  # also negative yaws
            views.append({"x": p[0], "y": p[1], "z": p[2], "yaw_deg": yaw, "pitch_deg": -45.0})
            waypoints.append({"kind": "view", "position": p, "yaw_deg": yaw, "pitch_deg": -45.0, "view": len(views) - 1})
    waypoints.append({"kind": "path", "position": [30.0, -20.0, ground + 60.0], "yaw_deg": 0.0, "pitch_deg": 0.0,
                      "view": -1})
    waypoints.append({"kind": "home", "position": home, "yaw_deg": 0.0, "pitch_deg": 0.0, "view": -1})
    distance = sum(math.dist(a["position"], b["position"]) for a, b in zip(waypoints, waypoints[1:]))
    samples, travelled = [], 0.0
    for a, b in zip(waypoints, waypoints[1:]):
        samples.append(a["position"] + [a["yaw_deg"], a["pitch_deg"], travelled, a["view"]])
        travelled += math.dist(a["position"], b["position"])
    samples.append(waypoints[-1]["position"] + [0.0, 0.0, travelled, -1])
    trajectory = {"format": "reconplan-trajectory", "version": 1, "home": home, "home_ground_z": ground,
                  "distance_m": distance, "duration_s": distance / 5.0, "images": len(views),
                  "flights": [{"views": list(range(len(views))), "distance_m": distance,
                               "duration_s": distance / 5.0, "images": len(views), "waypoints": waypoints,
                               "samples": samples}],
                  "max_speed_mps": 5.0, "waypoint_hold_s": 1.0}
    return views, trajectory


def georeference_input(case):
    """What `reconplan export` reads: the frame's definition (kind, CRS, origin, datum option)."""
    if case["kind"] == "tangent_plane":
        return {"kind": "tangent_plane", "geodetic_origin": case["geodetic_origin"],
                "vertical_datum_option": case["vertical_option"]}
    return {"kind": "crs", "crs": {"definition": case["crs"]}, "origin": {"crs": case["origin"]},
            "vertical_datum_option": case["vertical_option"]}


def run(command, **kwargs):
    result = subprocess.run(command, capture_output=True, text=True, **kwargs)
    if result.returncode != 0:
        print(result.stdout, result.stderr)
        raise SystemExit(f"FAIL: {' '.join(command)} exited with {result.returncode}")
    return result.stdout + result.stderr


def print_report(report):
    m = report.max
    print(f"{report.name}: {report.counts} positions up to {report.max_distance_m / 1000:.1f} km from the origin; "
          f"max error lat/lon {m['latlon_m'] * 1000:.4f} mm, height {m['height_m'] * 1000:.4f} mm, "
          f"heading {m['heading_deg']:.2e} deg")
    for f in report.failures[:20]:
        print("  FAIL", f)
    return not report.failures


def export_cases(reconplan, work):
    ok = True
    for case in CASES:
        plan_dir = os.path.join(work, case["name"])
        os.makedirs(plan_dir)
        views, trajectory = synthetic_plan(case["ground"])
        with open(os.path.join(plan_dir, "views.json"), "w") as f:
            json.dump({"views": views}, f)
        with open(os.path.join(plan_dir, "trajectory.json"), "w") as f:
            json.dump(trajectory, f)
        with open(os.path.join(plan_dir, "georeference.json"), "w") as f:
            json.dump(georeference_input(case), f)
        out = os.path.join(plan_dir, "export")
        command = [reconplan, "export", plan_dir, "-o", out, "--set", "mission.flavour=both"]
        for setting in case.get("export_set", []):
            command += ["--set", setting]
        log = run(command)
        report = check.Report(case["name"])
        ellipsoidal = case.get("ellipsoidal_available", True)
        check.check_outputs(out, trajectory, views, check.Reference(case), report, expect_geojson=ellipsoidal)
        with open(os.path.join(out, "georeference.json")) as f:
            written = json.load(f)
        report.require(written["ellipsoidal_heights_available"] == ellipsoidal, "georeference.json availability")
        if not ellipsoidal:
            report.require("skipped geojson" in log, "no warning about the skipped GeoJSON")
            hint = case.get("grid_hint")
            report.require(hint is None or hint in log, f"the warning does not name the grid {hint}")
            report.require("PROJ_DATA" in log, "the warning does not say where to put the grid")
        if case["kind"] == "crs" and case.get("vertical") == "EPSG:5773":
            report.require("has no vertical datum" in log, "no warning about the assumed EGM96 heights")
        ok &= print_report(report)
    return ok


def write_dsm(path, crs, origin, ground, pixel=2.0, size=40):
    """A GDAL GeoTIFF DSM in `crs`: flat ground with a 12 m block in the middle."""
    from osgeo import gdal, osr
    driver = gdal.GetDriverByName("GTiff")
    ds = driver.Create(path, size, size, 1, gdal.GDT_Float32)
    ds.SetGeoTransform([origin[0] - size * pixel / 2, pixel, 0, origin[1] + size * pixel / 2, 0, -pixel])
    srs = osr.SpatialReference()
    srs.SetFromUserInput(crs)
    ds.SetProjection(srs.ExportToWkt())
    band = ds.GetRasterBand(1)
    rows = [[ground + 12.0 if 14 <= i < 26 and 14 <= j < 26 else ground for i in range(size)] for j in range(size)]
    import array
    band.WriteRaster(0, 0, size, size, array.array("f", [v for row in rows for v in row]).tobytes())
    ds.FlushCache()


FAST_PLAN = """
proxy: {{source: {source}, path: {path}}}
sampling: {{density_per_m2: 0.5}}
heuristic: {{plugin: smith2018, max_distance_m: 40}}
airspace: {{model: height_map, min_distance_m: 3, ceiling_above_ground_m: 60}}
initial_views: {{pattern: nadir_grid, altitude_m: 30, forward_overlap: 0.5, side_overlap: 0.5}}
optimizer: none
tour: {{plugin: two_opt}}
trajectory: {{sample_spacing_m: 2}}
mission: {{flavour: both}}
"""


def plan_cases(reconplan, work):
    try:
        from osgeo import gdal  # noqa: F401
    except ImportError:
        print("SKIP plan: python3-gdal is not installed (apt-get install python3-gdal)")
        return None
    ok = True
    origin = utm_origin("EPSG:32631", 7.5, 47.0)
    dsm = os.path.join(work, "dsm_utm31n.tif")
    write_dsm(dsm, "EPSG:32631", origin, 480.0)
    # Swiss LV95 + LN02 heights (as swisstopo's DSMs): a compound CRS in the GeoTIFF; the Swiss
    # geoid grid is not in Debian's proj-data, so no GeoJSON, the rest exact.
    dsm_lv95 = os.path.join(work, "dsm_lv95_ln02.tif")
    write_dsm(dsm_lv95, "EPSG:2056+5728", utm_origin("EPSG:2056", 7.05, 46.25), 1500.0)
    city = os.path.join(work, "rotterdam_7415.city.json")
    with open(os.path.join(REPO, "tests", "data", "cityjson", "rotterdam_subset.json")) as f:
        model = json.load(f)
    model.setdefault("metadata", {})["referenceSystem"] = "https://www.opengis.net/def/crs/EPSG/0/7415"
    with open(city, "w") as f:
        json.dump(model, f)
    for name, source, path, case in [
            ("plan_dsm_utm31n", "dsm", dsm, {"kind": "crs", "crs": "EPSG:32631", "vertical": "EPSG:5773"}),
            ("plan_dsm_lv95_ln02", "dsm", dsm_lv95, {"kind": "crs", "crs": "EPSG:2056+5728", "ellipsoidal_available": False}),
            ("plan_cityjson_7415", "cityjson", city, {"kind": "crs", "crs": "EPSG:7415", "ellipsoidal_available": False})]:
        config = os.path.join(work, name + ".yaml")
        out = os.path.join(work, name)
        with open(config, "w") as f:
            f.write(FAST_PLAN.format(source=source, path=path))
        log = run([reconplan, "plan", "-c", config, "-o", out])
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        georeference = summary["results"]["missions"].get("georeference")
        with open(os.path.join(out, "georeference.json")) as f:
            written = json.load(f)
        # The reference's origin is what the reader chose (whole metres at the data's centre).
        case = dict(case, name=name, origin=written["origin"]["crs"])
        report = check.Report(name)
        report.require(georeference == written, "summary.json: the georeference differs from georeference.json")
        trajectory, views = check.load_plan(out)
        ellipsoidal = case.get("ellipsoidal_available", True)
        check.check_outputs(out, trajectory, views, check.Reference(case), report, expect_geojson=ellipsoidal)
        for path in ("colmap/images.txt", "colmap/cameras.txt", "colmap/georeference.json"):
            report.require(os.path.exists(os.path.join(out, path)), f"{path} missing")
        report.require("needs latitude/longitude" not in log, "a lat/lon format was skipped for want of an origin")
        ok &= print_report(report)
    return ok


def main():
    reconplan = sys.argv[1]
    which = sys.argv[2] if len(sys.argv) > 2 else "export"
    work = tempfile.mkdtemp(prefix=f"reconplan_georef_{which}_")
    try:
        ok = export_cases(reconplan, work) if which == "export" else plan_cases(reconplan, work)
        if ok is None:
            return 77
        print("OK" if ok else "FAIL")
        return 0 if ok else 1
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
