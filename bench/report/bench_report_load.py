#!/usr/bin/env python3
"""Benchmark (not a test): report.html of a city-size plan. Writes a synthetic plan output
directory of VIEWS views and SAMPLES samples (a 1 km² surface with 200 × 200 cells, views on a
grid at 40 m in flights of 500, trajectory samples every 0.5 m), runs `reconplan report` on it
and opens the page in headless chromium, several times. Prints the writer's time, the page size
and the time from navigation to a drawn, interactive page.

usage: bench_report_load.py --reconplan build/bin/reconplan [--views 10000] [--samples 2000000]
                            [--workdir /tmp/reconplan-report-bench] [--runs 3]
"""
import argparse
import json
import math
import os
import random
import struct
import subprocess
import sys
import time

# The DevTools pipe driver of the report's browser test (tests/report/report_browser_test.py).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "report"))
from report_browser_test import Browser, Page  # noqa: E402

SIZE_M = 1000.0


def surface_z(x, y):
    return 3.0 * math.sin(x / 60.0) * math.cos(y / 80.0)


def write_mesh(path, cells):
    vertices, faces = [], []
    for j in range(cells + 1):
        for i in range(cells + 1):
            x, y = SIZE_M * i / cells - SIZE_M / 2, SIZE_M * j / cells - SIZE_M / 2
            vertices.append((x, y, surface_z(x, y)))
    for j in range(cells):
        for i in range(cells):
            a = j * (cells + 1) + i
            faces += [(a, a + 1, a + cells + 2), (a, a + cells + 2, a + cells + 1)]
    with open(path, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
                 "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
                 % (len(vertices), len(faces))).encode())
        f.write(b"".join(struct.pack("<3f", *v) for v in vertices))
        f.write(b"".join(struct.pack("<B3i", 3, *t) for t in faces))


def write_samples(path, count, seed, shift):
    rng = random.Random(seed)
    record = struct.Struct("<6f3Bf")
    data = bytearray(record.size * count)
    side = int(math.sqrt(count))
    for k in range(count):
        i, j = k % side, k // side
        x = (i + rng.random()) / side * SIZE_M - SIZE_M / 2
        y = (j + rng.random()) / max(1, count // side) * SIZE_M - SIZE_M / 2
        h = max(0.0, 2.0 + 1.5 * math.sin(x / 40.0 + shift) * math.cos(y / 55.0) + rng.gauss(0, 0.3))
        record.pack_into(data, k * record.size, x, y, surface_z(x, y), 0.0, 0.0, 1.0, 128, 128, 128, h)
    with open(path, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\ncomment synthetic benchmark samples\nelement vertex %d\n"
                 "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
                 "property float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                 "property float reconstructability\nend_header\n" % count).encode())
        f.write(data)


def make_plan(directory, num_views, num_samples, reference_summary):
    os.makedirs(directory, exist_ok=True)
    side = int(math.ceil(math.sqrt(num_views)))
    views = []
    for k in range(num_views):
        i, j = k % side, k // side
        if j % 2:
            i = side - 1 - i  # boustrophedon, so that consecutive views are neighbours
        views.append({"x": SIZE_M * (i + 0.5) / side - SIZE_M / 2, "y": SIZE_M * (j + 0.5) / side - SIZE_M / 2,
                      "z": 40.0, "yaw_deg": (37.0 * k) % 360.0, "pitch_deg": -90.0 + (k % 5) * 10.0})
    with open(os.path.join(directory, "views.json"), "w") as f:
        json.dump({"views": views}, f)

    home = [-SIZE_M / 2 - 20.0, -SIZE_M / 2 - 20.0, 0.0]
    flights, per_flight = [], 500
    for start in range(0, num_views, per_flight):
        ids = list(range(start, min(num_views, start + per_flight)))
        points = [home] + [[views[v]["x"], views[v]["y"], views[v]["z"]] for v in ids] + [home]
        samples, distance = [], 0.0
        for a, b in zip(points, points[1:]):
            length = math.dist(a, b)
            steps = max(1, int(length / 0.5))
            for s in range(steps):
                t = s / steps
                samples.append([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2]), 0.0, -90.0,
                                distance + t * length, -1])
            distance += length
        samples.append(home + [0.0, -90.0, distance, -1])
        waypoints = [{"kind": "home", "position": home, "yaw_deg": 0, "pitch_deg": -90, "view": -1}]
        waypoints += [{"kind": "view", "position": points[n + 1], "yaw_deg": views[v]["yaw_deg"],
                       "pitch_deg": views[v]["pitch_deg"], "view": v} for n, v in enumerate(ids)]
        waypoints.append({"kind": "home", "position": home, "yaw_deg": 0, "pitch_deg": -90, "view": -1})
        flights.append({"views": ids, "distance_m": distance, "duration_s": distance / 5.0 + 2.0 * len(ids),
                        "images": len(ids), "routed_legs": 0, "spline_rerouted_legs": 0, "polyline_legs": 0,
                        "waypoints": waypoints, "sample_columns": ["x", "y", "z", "yaw_deg", "pitch_deg", "distance_m", "view"],
                        "samples": samples})
    trajectory = {"format": "reconplan-trajectory", "version": 1, "home": home, "home_ground_z": 0.0,
                  "distance_m": sum(f["distance_m"] for f in flights), "duration_s": sum(f["duration_s"] for f in flights),
                  "images": num_views, "details": {}, "flights": flights}
    with open(os.path.join(directory, "trajectory.json"), "w") as f:
        json.dump(trajectory, f)

    summary = dict(reference_summary)
    summary["output_dir"] = directory
    results = summary["results"]
    for stage in ("initial_views", "optimize"):
        results[stage]["figures"]["num_samples"] = num_samples
        results[stage]["figures"]["num_active_views"] = num_views
    results["trajectory"] = {"flights": [{k: f[k] for k in ("views", "distance_m", "duration_s", "images", "routed_legs")}
                                         for f in flights], "distance_m": trajectory["distance_m"],
                             "duration_s": trajectory["duration_s"], "images": num_views, "details": {}}
    for f in results["trajectory"]["flights"]:
        f["views"] = len(f["views"])
    with open(os.path.join(directory, "summary.json"), "w") as f:
        json.dump(summary, f)
    write_mesh(os.path.join(directory, "proxy.ply"), 200)
    write_samples(os.path.join(directory, "initial_samples.ply"), num_samples, 1, 0.0)
    write_samples(os.path.join(directory, "samples.ply"), num_samples, 2, 1.0)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--reconplan", required=True)
    parser.add_argument("--views", type=int, default=10000)
    parser.add_argument("--samples", type=int, default=2000000)
    parser.add_argument("--workdir", default="/tmp/reconplan-report-bench")
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()

    reference = os.path.join(args.workdir, "reference")
    if not os.path.isfile(os.path.join(reference, "summary.json")):
        subprocess.run([args.reconplan, "plan", "-q", "-o", reference, "--set", "optimizer.max_time_s=2"], check=True,
                       stdout=subprocess.DEVNULL)
    with open(os.path.join(reference, "summary.json")) as f:
        reference_summary = json.load(f)
    plan = os.path.join(args.workdir, "plan_%d_views_%d_samples" % (args.views, args.samples))
    if not os.path.isfile(os.path.join(plan, "samples.ply")):
        started = time.time()
        make_plan(plan, args.views, args.samples, reference_summary)
        print("synthetic plan: %d views, %d samples in %s (%.1f s to write)" % (args.views, args.samples, plan, time.time() - started))
    else:
        print("synthetic plan: %s (reused)" % plan)
    print("load average: %.1f %.1f %.1f on %d cores" % (os.getloadavg() + (os.cpu_count(),)))

    started = time.time()
    subprocess.run([args.reconplan, "report", "-q", plan], check=True, stdout=subprocess.DEVNULL)
    writer_s = time.time() - started
    report = os.path.join(plan, "report.html")
    size_mb = os.path.getsize(report) / 1e6
    print("reconplan report: %.2f s, report.html %.1f MB" % (writer_s, size_mb))

    import shutil
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    width, height = 1400, 900
    for run in range(args.runs):
        browser = Browser(chromium, width, height)
        try:
            page = Page(browser, width, height)
            sent = time.time()
            page.send("Page.navigate", {"url": "file://" + os.path.abspath(report)}, timeout=120)
            while not page.evaluate("!!(window.reconplanReport && (window.reconplanReport.ready || window.reconplanReport.errors.length))"):
                time.sleep(0.05)
            page.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => r(1))))")
            state = page.evaluate("({errors: reconplanReport.errors, readyEpoch: reconplanReport.readyEpochMs, "
                                  "readyAt: reconplanReport.readyAtMs, timings: reconplanReport.timingsMs})")
            errors = state["errors"] + page.collect_errors()
            t = state["timings"]
            # The page's own clock: DevTools answers late while the page is busy, so the driver's
            # polling would overstate the time.
            print("run %d: navigate sent → interactive %.2f s, first frame drawn %.2f s after that "
                  "(page: HTML read and parsed %.2f s, data decoded %.2f s, scene built %.2f s); errors: %s"
                  % (run + 1, state["readyEpoch"] / 1000 - sent, t.get("first_frame", float("nan")) / 1000,
                     (state["readyAt"] - t["data"] - t["scene"]) / 1000, t["data"] / 1000, t["scene"] / 1000,
                     errors or "none"))
        finally:
            browser.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
