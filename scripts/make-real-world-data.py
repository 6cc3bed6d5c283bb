#!/usr/bin/python3
"""Test data like real inputs (issue 16), written with GDAL and plain JSON:

  steep_dsm.tif       150 m x 150 m DSM in UTM 32N (EPSG:32632), 0.5 m pixels: a pit at 100 m next to an
                      upper terrace 118 m higher, a slope between them, buildings on both levels and
                      single-pixel masts (what a 3x3 median filter removes)
  scattered.city.json CityJSON 2.0 in RD New (EPSG:28992): small buildings scattered over 10 km x 10 km (--spread-m) on
                      ground rising 60 m across, each with a tree (PlantCover) and a bench (CityFurniture)

Usage: make-real-world-data.py OUT_DIR [--buildings N] [--spread-m M]
"""
import json
import math
import random
import sys
from pathlib import Path

from osgeo import gdal, osr


def steep_dsm(path: Path) -> None:
    w = h = 300
    pixel = 0.5
    x0, y0 = 500000.0, 5000150.0
    rng = random.Random(1)
    z = [[0.0] * w for _ in range(h)]
    for row in range(h):
        for col in range(w):
            x = col * pixel
            ground = 100.0 if x < 60 else (218.0 if x > 90 else 100.0 + 118.0 * (x - 60) / 30.0)
            z[row][col] = ground
    # buildings: 12 m x 12 m blocks, 10-20 m high, on the pit floor and on the terrace
    for bx, by in [(10, 20), (35, 60), (15, 110), (100, 30), (125, 80), (105, 125)]:
        height = rng.uniform(10, 20)
        for row in range(int(by / pixel), int((by + 12) / pixel)):
            for col in range(int(bx / pixel), int((bx + 12) / pixel)):
                z[row][col] += height
    for col, row in [(40, 200), (150, 150), (250, 40), (200, 260)]:
        z[row][col] += 15.0  # masts
    ds = gdal.GetDriverByName("GTiff").Create(str(path), w, h, 1, gdal.GDT_Float32)
    ds.SetGeoTransform([x0, pixel, 0, y0, 0, -pixel])
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(32632)
    ds.SetProjection(srs.ExportToWkt())
    band = ds.GetRasterBand(1)
    band.WriteRaster(0, 0, w, h, b"".join(__import__("struct").pack(f"<{w}f", *z[row]) for row in range(h)))
    ds = None


def box(vertices, x, y, z0, sx, sy, sz):
    base = len(vertices)
    for level in (0, 1):
        for dx, dy in ((0, 0), (sx, 0), (sx, sy), (0, sy)):
            vertices.append([round(x + dx, 3), round(y + dy, 3), round(z0 + level * sz, 3)])
    v = lambda k: base + k
    return [[[[v(0), v(3), v(2), v(1)]], [[v(4), v(5), v(6), v(7)]], [[v(0), v(1), v(5), v(4)]],
             [[v(1), v(2), v(6), v(5)]], [[v(2), v(3), v(7), v(6)]], [[v(3), v(0), v(4), v(7)]]]]


def scattered(path: Path, count: int, spread: float) -> None:
    rng = random.Random(2)
    vertices, objects = [], {}
    x0, y0 = 150000.0, 460000.0
    for k in range(count):
        x, y = x0 + rng.uniform(0, spread), y0 + rng.uniform(0, spread)
        ground = 60.0 * (x - x0) / spread
        sx, sy, sz = rng.uniform(8, 16), rng.uniform(8, 16), rng.uniform(6, 18)
        objects[f"b{k}"] = {"type": "Building", "geometry": [{"type": "Solid", "lod": "1",
                            "boundaries": box(vertices, x, y, ground, sx, sy, sz)}]}
        objects[f"t{k}"] = {"type": "PlantCover", "geometry": [{"type": "Solid", "lod": "1",
                            "boundaries": box(vertices, x + sx + 4, y, ground, 4, 4, rng.uniform(8, 16))}]}
        objects[f"f{k}"] = {"type": "CityFurniture", "geometry": [{"type": "Solid", "lod": "1",
                            "boundaries": box(vertices, x, y - 4, ground, 2, 0.6, 1.0)}]}
    doc = {"type": "CityJSON", "version": "2.0",
           "metadata": {"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/28992"},
           "CityObjects": objects, "vertices": vertices}
    path.write_text(json.dumps(doc))


def main() -> None:
    out = Path(sys.argv[1])
    count = int(sys.argv[sys.argv.index("--buildings") + 1]) if "--buildings" in sys.argv else 20
    out.mkdir(parents=True, exist_ok=True)
    steep_dsm(out / "steep_dsm.tif")
    spread = float(sys.argv[sys.argv.index("--spread-m") + 1]) if "--spread-m" in sys.argv else 10000.0
    scattered(out / "scattered.city.json", count, spread)
    print(f"wrote {out / 'steep_dsm.tif'} and {out / 'scattered.city.json'} ({count} buildings)")


if __name__ == "__main__":
    main()
