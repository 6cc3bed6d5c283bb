#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into DIR/<target>/: small valid inputs of every
format a reader accepts (the fuzzer mutates from there), plus the repository's own test data
(configs/*.yaml, tests/data/cityjson). Usage: make_seeds.py REPO_ROOT DIR"""
import glob
import os
import shutil
import struct
import sys

repo, out = sys.argv[1], sys.argv[2]


def put(target, name, data):
    os.makedirs(os.path.join(out, target), exist_ok=True)
    with open(os.path.join(out, target, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_F = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4), (1, 2, 6), (1, 6, 5), (2, 3, 7),
          (2, 7, 6), (3, 0, 4), (3, 4, 7)]
obj = "".join(f"v {x} {y} {z}\n" for x, y, z in CUBE_V) + "".join(f"f {a+1} {b+1} {c+1}\n" for a, b, c in CUBE_F)
off = "OFF\n8 12 0\n" + "".join(f"{x} {y} {z}\n" for x, y, z in CUBE_V) + "".join(f"3 {a} {b} {c}\n" for a, b, c in CUBE_F)
coff = "COFF\n8 12 0\n" + "".join(f"{x} {y} {z} 255 0 0 255\n" for x, y, z in CUBE_V) + \
       "".join(f"3 {a} {b} {c}\n" for a, b, c in CUBE_F)
head = ("element vertex 8\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
        "property uchar green\nproperty uchar blue\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n")
ply_ascii = "ply\nformat ascii 1.0\ncomment seed\n" + head + "".join(f"{x} {y} {z} 10 20 30\n" for x, y, z in CUBE_V) + \
            "".join(f"3 {a} {b} {c}\n" for a, b, c in CUBE_F)
body_le = b"".join(struct.pack("<3f3B", x, y, z, 1, 2, 3) for x, y, z in CUBE_V) + \
          b"".join(struct.pack("<B3i", 3, a, b, c) for a, b, c in CUBE_F)
body_be = b"".join(struct.pack(">3f3B", x, y, z, 1, 2, 3) for x, y, z in CUBE_V) + \
          b"".join(struct.pack(">B3i", 3, a, b, c) for a, b, c in CUBE_F)
ply_le = b"ply\nformat binary_little_endian 1.0\n" + head.encode() + body_le
ply_be = b"ply\nformat binary_big_endian 1.0\n" + head.encode() + body_be
# fuzz_mesh: the first byte picks the extension (0 obj, 1 off, 2 ply)
put("fuzz_mesh", "cube.obj", b"\x00" + obj.encode())
put("fuzz_mesh", "cube.off", b"\x01" + off.encode())
put("fuzz_mesh", "cube.coff", b"\x01" + coff.encode())
put("fuzz_mesh", "cube_ascii.ply", b"\x02" + ply_ascii.encode())
put("fuzz_mesh", "cube_le.ply", b"\x02" + ply_le)
put("fuzz_mesh", "cube_be.ply", b"\x02" + ply_be)

cloud_head = ("ply\nformat {}\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
              "property float nx\nproperty float ny\nproperty float nz\nproperty float quality\nend_header\n")
pts = [(0, 0, 0), (1, 0, 0.5), (0, 1, 1), (1, 1, 2)]
# fuzz_point_cloud: the first byte picks the extension (0 .ply, 1 .las)
put("fuzz_point_cloud", "ascii.ply", b"\x00" + (cloud_head.format("ascii 1.0") +
    "".join(f"{x} {y} {z} 0 0 1 0.5\n" for x, y, z in pts)).encode())
put("fuzz_point_cloud", "le.ply", b"\x00" + cloud_head.format("binary_little_endian 1.0").encode() +
    b"".join(struct.pack("<7f", x, y, z, 0, 0, 1, 0.5) for x, y, z in pts))
put("fuzz_point_cloud", "be_double.ply", b"\x00" + cloud_head.format("binary_big_endian 1.0").replace(
    "float x\nproperty float y\nproperty float z", "double x\nproperty double y\nproperty double z").encode() +
    b"".join(struct.pack(">3d4f", x, y, z, 0, 0, 1, 0.5) for x, y, z in pts))


def las(minor, fmt, points, wkt=b""):
    """A LAS file after the ASPRS tables (LAS 1.2 / 1.4 R15), as tests/io/las_writer.h writes it."""
    header_size = 375 if minor >= 4 else 227
    record_length = {1: 28, 2: 26, 6: 30, 7: 36}[fmt]
    vlr = b""
    if wkt:
        payload = wkt + b"\0"
        vlr = struct.pack("<H16sHH32s", 0, b"LASF_Projection", 2112, len(payload), b"") + payload
    h = bytearray(header_size)
    h[0:4] = b"LASF"
    h[24], h[25] = 1, minor
    struct.pack_into("<HIIBH", h, 94, header_size, header_size + len(vlr), 1 if wkt else 0, fmt, record_length)
    struct.pack_into("<I", h, 107, 0 if minor >= 4 else len(points))
    struct.pack_into("<3d3d", h, 131, 0.001, 0.001, 0.001, 500000.0, 5000000.0, 0.0)
    if minor >= 4:
        struct.pack_into("<Q", h, 247, len(points))
    body = b""
    for i, (x, y, z) in enumerate(points):
        r = bytearray(record_length)
        struct.pack_into("<3i", r, 0, int(x * 1000), int(y * 1000), int(z * 1000))
        r[15 if fmt <= 5 else 16] = 2 if i % 2 else 6
        body += bytes(r)
    return bytes(h) + vlr + body


put("fuzz_point_cloud", "las12.las", b"\x01" + las(2, 1, pts, b'PROJCS["WGS 84 / UTM zone 32N",GEOGCS["WGS 84"]]'))
put("fuzz_point_cloud", "las14.las", b"\x01" + las(4, 6, pts))
put("fuzz_point_cloud", "las12_rgb.las", b"\x01" + las(2, 2, pts))

csv = "# views\nx,y,z,yaw_deg,pitch_deg\n0,0,25,0,-90\n10.5,-3,30,45,-60\n"
put("fuzz_views", "views.csv", b"\x01" + csv.encode())
put("fuzz_views", "views.json", b"\x00" + b'{"views": [\n  {"x": 0, "y": 0, "z": 25, "yaw_deg": 0, "pitch_deg": -90},\n'
    b'  {"x": 1e3, "y": -2.5, "z": 30, "yaw_deg": 90, "pitch_deg": -45}\n]}\n')

for path in sorted(glob.glob(os.path.join(repo, "configs", "*.yaml"))):
    shutil.copy(path, os.path.join(out, "fuzz_config") if os.path.isdir(os.path.join(out, "fuzz_config"))
                else (os.makedirs(os.path.join(out, "fuzz_config")) or os.path.join(out, "fuzz_config")))
put("fuzz_config", "anchors.yaml", "a: &a {x: 1, y: [1, 2]}\nb: *a\nc: 'quoted ''s'\nd: \"esc\\\"aped\"\ne: |\n  block\n")

for path in sorted(glob.glob(os.path.join(repo, "tests", "data", "cityjson", "*.json"))):
    os.makedirs(os.path.join(out, "fuzz_cityjson"), exist_ok=True)
    shutil.copy(path, os.path.join(out, "fuzz_cityjson"))

# A building and two trees placed from one geometry template (GeometryInstance), with a transform.
instance = ('{"type": "GeometryInstance", "template": 0, "boundaries": [%d], '
            '"transformationMatrix": [0, -2, 0, 0, 2, 0, 0, 0, 0, 0, 3, 0.5, 0, 0, 0, 1]}')
faces = "[[[0,3,2,1]],[[4,5,6,7]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]"
put("fuzz_cityjson", "templates.city.json",
    '{"type": "CityJSON", "version": "2.0", "transform": {"scale": [0.01, 0.01, 0.01], "translate": [85000, 446000, 0]},'
    ' "metadata": {"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/7415"},'
    ' "geometry-templates": {"templates": [{"type": "MultiSurface", "lod": "2", "boundaries": ' + faces + '}],'
    ' "vertices-templates": ' + str([list(v) for v in CUBE_V]) + '},'
    ' "CityObjects": {"b": {"type": "Building", "geometry": [{"type": "MultiSurface", "lod": "1", "boundaries": ' +
    faces + '}]}, "t1": {"type": "SolitaryVegetationObject", "geometry": [' + instance % 8 + ']},'
    ' "t2": {"type": "CityFurniture", "geometry": [' + instance % 9 + ']}},'
    ' "vertices": [[0,0,0],[1000,0,0],[1000,1000,0],[0,1000,0],[0,0,600],[1000,0,600],[1000,1000,600],[0,1000,600],'
    '[3000,4000,0],[5000,0,0]]}\n')

# The same kind of model as a CityJSONSeq: a header line, then one CityJSONFeature per line.
put("fuzz_cityjson", "sequence.city.jsonl",
    '{"type": "CityJSON", "version": "2.0", "transform": {"scale": [0.01, 0.01, 0.01], "translate": [85000, 446000, 0]},'
    ' "geometry-templates": {"templates": [{"type": "MultiSurface", "lod": "2", "boundaries": ' + faces + '}],'
    ' "vertices-templates": ' + str([list(v) for v in CUBE_V]) + '}, "CityObjects": {}, "vertices": []}\n'
    '{"type": "CityJSONFeature", "id": "b", "CityObjects": {"b": {"type": "Building", "geometry": [{"type": "Solid",'
    ' "lod": "1", "boundaries": [' + faces + ']}]}}, "vertices": [[0,0,0],[1000,0,0],[1000,1000,0],[0,1000,0],'
    '[0,0,600],[1000,0,600],[1000,1000,600],[0,1000,600]]}\n'
    '{"type": "CityJSONFeature", "id": "t", "CityObjects": {"t": {"type": "SolitaryVegetationObject", "geometry": [' +
    instance % 0 + ']}}, "vertices": [[3000,4000,0]]}\n')

# fuzz_geofence: the first byte picks the origin (0 local, 1 UTM 500000/5000000 subtracted)
put("fuzz_geofence", "denhaag.geojson", b"\x00" + open(os.path.join(repo, "tests", "report", "denhaag_geofence.geojson"), "rb").read())
put("fuzz_geofence", "utm_multipolygon.geojson", b"\x01" + (
    '{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"kind": "include"}, "geometry":'
    ' {"type": "MultiPolygon", "coordinates": [[[[499900, 4999900], [500100, 4999900], [500100, 5000100],'
    ' [499900, 5000100], [499900, 4999900]], [[499990, 4999990], [500010, 4999990], [500000, 5000010]]],'
    ' [[[500200, 5000200], [500300, 5000200], [500250, 5000300]]]]}}, {"type": "Feature", "properties":'
    ' {"kind": "exclude", "name": "no-fly"}, "geometry": {"type": "Polygon", "coordinates": [[[500000, 5000000],'
    ' [500050, 5000000], [500050, 5000050], [500000, 5000050]]]}}]}').encode())

# fuzz_plan_files: the first byte picks the file (0 trajectory.json, 1 georeference.json); the seeds
# are a real plan's files (tests/fuzz/seeds/plan_files: `reconplan plan` on the default scene with a
# geodetic origin, its trajectory samples cut to 12, and the georeferences of CityJSON plans in
# RD New + NAP and UTM 31N).
seeds = os.path.join(repo, "tests", "fuzz", "seeds", "plan_files")
put("fuzz_plan_files", "trajectory.json", b"\x00" + open(os.path.join(seeds, "trajectory.json"), "rb").read())
for path in sorted(glob.glob(os.path.join(seeds, "georeference_*.json"))):
    put("fuzz_plan_files", os.path.basename(path), b"\x01" + open(path, "rb").read())


def geotiff(order, width, height, epsg, vertical_epsg=0, nodata=b"-9999\0"):
    """A north-up float32 GeoTIFF (one strip, 0.5 m pixels at UTM 500000/5000008), written from
    the TIFF 6.0 and GeoTIFF 1.1 tables: the tags GDAL reads for the geotransform and the CRS."""
    values = [2.0 + (i % width) * 0.25 + (10.0 if 2 <= i // width < 4 else 0.0) for i in range(width * height)]
    values[-1] = -9999.0
    pixels = struct.pack(order + "%df" % len(values), *values)
    keys = [1, 1, 0, 3 + (1 if vertical_epsg else 0), 1024, 0, 1, 1, 1025, 0, 1, 1, 3072, 0, 1, epsg]
    if vertical_epsg:
        keys += [4096, 0, 1, vertical_epsg]
    extra = [(33550, 12, struct.pack(order + "3d", 0.5, 0.5, 0.0)),
             (33922, 12, struct.pack(order + "6d", 0, 0, 0, 500000.0, 5000008.0, 0.0)),
             (34735, 3, struct.pack(order + "%dH" % len(keys), *keys)),
             (42113, 2, nodata)]
    sizes = {2: 1, 3: 2, 4: 4, 12: 8}
    tags = [(256, 3, struct.pack(order + "H", width)), (257, 3, struct.pack(order + "H", height)),
            (258, 3, struct.pack(order + "H", 32)), (259, 3, struct.pack(order + "H", 1)),
            (262, 3, struct.pack(order + "H", 1)), (273, 4, None), (277, 3, struct.pack(order + "H", 1)),
            (278, 3, struct.pack(order + "H", height)), (279, 4, struct.pack(order + "I", len(pixels))),
            (284, 3, struct.pack(order + "H", 1)), (339, 3, struct.pack(order + "H", 3))] + extra
    ifd_size = 2 + 12 * len(tags) + 4
    data_at = 8 + ifd_size
    blobs, entries = b"", []
    for tag, kind, value in tags:
        if value is None:  # StripOffsets: after the IFD and the out-of-line values
            entries.append((tag, kind, 1, None))
            continue
        count = len(value) // sizes[kind]
        if len(value) <= 4:
            entries.append((tag, kind, count, value.ljust(4, b"\0")))
        else:
            entries.append((tag, kind, count, struct.pack(order + "I", data_at + len(blobs))))
            blobs += value + (b"\0" if len(value) % 2 else b"")
    strip_at = data_at + len(blobs)
    ifd = struct.pack(order + "H", len(entries))
    for tag, kind, count, value in entries:
        ifd += struct.pack(order + "HHI", tag, kind, count) + (value if value is not None else struct.pack(order + "I", strip_at))
    ifd += struct.pack(order + "I", 0)
    magic = b"II*\0" if order == "<" else b"MM\0*"
    return magic + struct.pack(order + "I", 8) + ifd + blobs + pixels


# fuzz_dsm: the first byte picks the extension (0 .tif, 1 .asc, 2 .xyz)
put("fuzz_dsm", "utm32n_le.tif", b"\x00" + geotiff("<", 6, 5, 32632))
put("fuzz_dsm", "utm32n_egm96_be.tif", b"\x00" + geotiff(">", 5, 4, 32632, vertical_epsg=5773))
put("fuzz_dsm", "grid.asc", b"\x01" + b"ncols 4\nnrows 3\nxllcorner 500000\nyllcorner 5000000\ncellsize 0.5\n"
    b"NODATA_value -9999\n1 2 3 4\n5 6 -9999 8\n9 10 11 12\n")
put("fuzz_dsm", "grid.xyz", b"\x02" + "".join(f"{500000 + 0.5 * c} {5000001 - 0.5 * r} {r + c}\n"
                                                for r in range(3) for c in range(3)).encode())

# fuzz_report: the first byte picks the file (0 summary.json, 1 trajectory.json); the summaries are
# those of the plans above (tests/fuzz/seeds/report: a geodetic origin, a CityJSON in RD New + NAP).
for path in sorted(glob.glob(os.path.join(repo, "tests", "fuzz", "seeds", "report", "summary_*.json"))):
    put("fuzz_report", os.path.basename(path), b"\x00" + open(path, "rb").read())
put("fuzz_report", "trajectory.json", b"\x01" + open(os.path.join(seeds, "trajectory.json"), "rb").read())

# fuzz_area_of_interest: the first byte picks the georeference (0 local, 1 UTM 32N at 500000/5000000)
put("fuzz_area_of_interest", "lonlat_square.geojson", b"\x01" + (
    '{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",'
    ' "coordinates": [[[8.9995, 45.0995], [9.0005, 45.0995], [9.0005, 45.1005], [8.9995, 45.1005], [8.9995, 45.0995]]]}}]}'
).encode())
put("fuzz_area_of_interest", "utm_multipolygon.geojson", b"\x01" + (
    '{"type": "GeometryCollection", "geometries": [{"type": "MultiPolygon", "coordinates": [[[[500010, 5000010],'
    ' [500030, 5000010], [500030, 5000030], [500010, 5000030]]], [[[500100, 5000100], [500150, 5000100],'
    ' [500120, 5000160]]]]}]}').encode())
put("fuzz_area_of_interest", "local.geojson", b"\x00" + b'{"type": "Polygon", "coordinates": [[[-50, -50], [50, -50], [50, 50], [-50, 50]]]}')

# fuzz_colmap_images: an images.txt as COLMAP writes it (IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME,
# then the image's 2D points), three rendered views
put("fuzz_colmap_images", "images.txt",
    "# Image list with two lines of data per image:\n#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
    "#   POINTS2D[] as (X, Y, POINT3D_ID)\n# Number of images: 3, mean observations per image: 0\n"
    "1 1 0 0 0 -20 20 25 1 view_00000.png\n\n"
    "2 0.7071067811865476 0 0 0.7071067811865476 0 0 30 1 view_00001.png\n1024.5 768.25 -1 10 20 3\n"
    "3 0 1 0 0 5 -5 40 1 view_00002.png\n\n")
