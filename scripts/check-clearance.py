#!/usr/bin/python3
"""Independent check of a plan's clearance against the raw input (issue 16): the distance from every
view, waypoint and trajectory sample of OUT_DIR to the unfiltered DSM pixels (each the top square of
its column) or to every triangle of every CityJSON object, by brute force with numpy. Uses none of
reconplan's geometry code.

Usage: check-clearance.py OUT_DIR (--dsm FILE | --cityjson FILE) [--min-distance M]
Prints the smallest distance and the number of points closer than M (default 2.5); exits 1 if any.
"""
import json
import sys
from pathlib import Path

import numpy as np


def plan_points(out: Path):
    summary = json.loads((out / "summary.json").read_text())
    origin = np.array(summary["results"]["proxy"]["georeference"]["origin"], dtype=float)
    points = []
    trajectory = out / "trajectory.json"
    if trajectory.exists():
        t = json.loads(trajectory.read_text())
        for f in t["flights"]:
            points += [w["position"] for w in f["waypoints"]]
            points += [s[:3] for s in f["samples"]]
    lines = [l for l in (out / "views.csv").read_text().splitlines() if l and not l.startswith("#")]
    header = lines[0].split(",")
    ix, iy, iz = header.index("x"), header.index("y"), header.index("z")
    for line in lines[1:]:
        cols = line.split(",")
        points.append([float(cols[ix]), float(cols[iy]), float(cols[iz])])
    return np.array(points, dtype=float) + origin


def dsm_distances(points, path):
    from osgeo import gdal
    ds = gdal.Open(str(path))
    z = ds.GetRasterBand(1).ReadAsArray().astype(float)
    nodata = ds.GetRasterBand(1).GetNoDataValue()
    if nodata is not None:
        z[z == nodata] = -np.inf
    x0, px, _, y0, _, py = ds.GetGeoTransform()
    cols = x0 + px * np.arange(z.shape[1])
    rows = y0 + py * np.arange(z.shape[0])  # top edge of each row (py < 0)
    X0, Y1 = np.meshgrid(cols, rows)
    X1, Y0 = X0 + px, Y1 + py
    out = []
    for p in points:
        dx = np.maximum(np.maximum(X0 - p[0], 0), p[0] - X1)
        dy = np.maximum(np.maximum(Y0 - p[1], 0), p[1] - Y1)
        dz = np.maximum(p[2] - z, 0)
        out.append(np.sqrt(dx * dx + dy * dy + dz * dz).min())
    return np.array(out)


def triangles_of(doc):
    scale = np.array(doc.get("transform", {}).get("scale", [1, 1, 1]), dtype=float)
    translate = np.array(doc.get("transform", {}).get("translate", [0, 0, 0]), dtype=float)
    v = np.array(doc["vertices"], dtype=float) * scale + translate
    tris = []

    def rings(node, depth):
        if depth == 0:
            ring = node[0]  # outer ring; fan triangulation is enough for the convex test objects
            for k in range(1, len(ring) - 1):
                tris.append((v[ring[0]], v[ring[k]], v[ring[k + 1]]))
        else:
            for child in node:
                rings(child, depth - 1)

    depth = {"MultiSurface": 1, "CompositeSurface": 1, "Solid": 2, "MultiSolid": 3, "CompositeSolid": 3}
    for obj in doc["CityObjects"].values():
        for g in obj.get("geometry", []):
            if g["type"] in depth:
                rings(g["boundaries"], depth[g["type"]])
    return np.array(tris)


def point_triangle_distances(p, tri):
    # Ericson, Real-Time Collision Detection 5.1.5, vectorised over triangles
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = (ab * ap).sum(1), (ac * ap).sum(1)
    bp, cp = p - b, p - c
    d3, d4 = (ab * bp).sum(1), (ac * bp).sum(1)
    d5, d6 = (ab * cp).sum(1), (ac * cp).sum(1)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    denom = va + vb + vc
    with np.errstate(divide="ignore", invalid="ignore"):
        v = vb / denom
        w = vc / denom
    q = a + ab * v[:, None] + ac * w[:, None]  # interior
    def sel(mask, value):
        q[mask] = value[mask]
    with np.errstate(divide="ignore", invalid="ignore"):
        t_ab = d1 / (d1 - d3); t_ac = d2 / (d2 - d6); t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
    sel((va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0), b + (c - b) * t_bc[:, None])
    sel((vb <= 0) & (d2 >= 0) & (d6 <= 0), a + ac * t_ac[:, None])
    sel((vc <= 0) & (d1 >= 0) & (d3 <= 0), a + ab * t_ab[:, None])
    sel((d6 >= 0) & (d5 <= d6), c)
    sel((d3 >= 0) & (d4 <= d3), b)
    sel((d1 <= 0) & (d2 <= 0), a)
    return np.linalg.norm(q - p, axis=1)


def main():
    out = Path(sys.argv[1])
    md = float(sys.argv[sys.argv.index("--min-distance") + 1]) if "--min-distance" in sys.argv else 2.5
    points = plan_points(out)
    if "--dsm" in sys.argv:
        d = dsm_distances(points, sys.argv[sys.argv.index("--dsm") + 1])
    else:
        doc = json.loads(Path(sys.argv[sys.argv.index("--cityjson") + 1]).read_text())
        tri = triangles_of(doc)
        d = np.array([point_triangle_distances(p, tri).min() for p in points])
    bad = int((d < md - 1e-6).sum())
    print(f"{len(points)} points (views, waypoints, trajectory samples): closest {d.min():.3f} m, "
          f"{bad} closer than {md} m")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
