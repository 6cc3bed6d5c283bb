#!/usr/bin/env python3
"""Image pairs for COLMAP's matches_importer from the known poses of `reconplan render` (instead of
exhaustive matching, which costs ~0.15 s per pair on one CPU thread: 6786 pairs for 117 images).
See docs/benchmark.md.

A pair is kept when the points where the two optical axes meet the ground plane z = GROUND lie
within RADIUS metres of each other and the viewing directions differ by at most MAX_ANGLE degrees.
An axis that does not descend by at least 5° is cut at MAX_RANGE metres.

  colmap-pairs.py views.csv pairs.txt [RADIUS=15] [MAX_ANGLE=90] [GROUND=0]

views.csv is the render's copy of the view file (x, y, z, yaw_deg, pitch_deg in ENU metres and
degrees); image k is named view_NNNNN.png as the render names it.
"""
import csv, math, sys

if len(sys.argv) < 3:
    sys.exit(__doc__)
views_csv, out = sys.argv[1], sys.argv[2]
radius = float(sys.argv[3]) if len(sys.argv) > 3 else 15.0
max_angle = float(sys.argv[4]) if len(sys.argv) > 4 else 90.0
GROUND = float(sys.argv[5]) if len(sys.argv) > 5 else 0.0
MAX_RANGE = 30.0

views = []
with open(views_csv) as f:
    rows = [r for r in f if not r.startswith("#")]
for r in csv.DictReader(rows):
    x, y, z = float(r["x"]), float(r["y"]), float(r["z"])
    yaw, pitch = math.radians(float(r["yaw_deg"])), math.radians(float(r["pitch_deg"]))
    d = (math.sin(yaw) * math.cos(pitch), math.cos(yaw) * math.cos(pitch), math.sin(pitch))
    t = (z - GROUND) / -d[2] if d[2] < -math.sin(math.radians(5)) else MAX_RANGE
    t = min(t, 3 * MAX_RANGE)
    views.append(((x + t * d[0], y + t * d[1], z + t * d[2]), d))

cos_max = math.cos(math.radians(max_angle))
pairs = []
for i in range(len(views)):
    for j in range(i + 1, len(views)):
        (a, da), (b, db) = views[i], views[j]
        if math.dist(a, b) <= radius and sum(p * q for p, q in zip(da, db)) >= cos_max:
            pairs.append((i, j))
with open(out, "w") as f:
    for i, j in pairs:
        f.write(f"view_{i:05d}.png view_{j:05d}.png\n")
print(f"{len(pairs)} pairs of {len(views)} views ({len(views) * (len(views) - 1) // 2} exhaustive), "
      f"{2 * len(pairs) / max(1, len(views)):.1f} per view")
