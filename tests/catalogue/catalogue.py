#!/usr/bin/env python3
"""The bad-input catalogue: runs the real `reconplan` binary on broken configs, meshes, point
clouds, CityJSON, rasters, view and trajectory files and output paths, and checks that each one
ends the way a user needs:

  * the expected exit code (2 for a usage or input error, 1 for a failure, 0 for the controls);
  * no crash (a signal), no "internal error", no "terminate called";
  * exactly one "[error]" line on stderr, naming the input (`expect` is a substring of it);
  * `absent` files (e.g. a lock file or a staging directory) do not exist after the run.

Usage: catalogue.py RECONPLAN [GROUP ...]   (no group: all; --list prints the cases, --groups the groups)
Cases of a group run in parallel; each gets its own scratch directory.
"""
import concurrent.futures
import os
import shutil
import struct
import subprocess
import sys
import tempfile

CASES = []


def case(group, name, args, rc=2, expect="", files=None, mkdirs=(), timeout=60, absent=()):
    CASES.append(dict(group=group, name=f"{group}.{name}", args=args, rc=rc, expect=expect,
                      files=files or {}, mkdirs=mkdirs, timeout=timeout, absent=absent))


# --- configs: `reconplan plan -c c.yaml` fails before any stage runs ---------------------------
def config(name, text, expect, rc=2, extra=()):
    case("config", name, ["plan", "-c", "{d}/c.yaml", "-o", "{d}/out", *extra], rc, expect, {"c.yaml": text})


config("tab_indent", "seed: 1\nscene:\n\tpreset: town-small\n", "c.yaml:")
config("unclosed_double_quote", 'seed: 1\noutput_dir: "out/x\n', "c.yaml:2:")
config("unclosed_single_quote", "scene:\n  preset: 'town-small\n", "c.yaml:2:")
config("unclosed_flow_sequence", "mission:\n  formats: [qgc, kml\n", "c.yaml:")
config("unclosed_flow_map", "flights:\n  home: {x: 1\n", "c.yaml:")
config("duplicate_key", "seed: 1\nseed: 2\n", "duplicate key 'seed'")
config("duplicate_nested_key", "camera:\n  preset: sony-nex7\n  preset: sony-nex7\n", "duplicate key 'preset'")
config("top_level_list", "- 1\n- 2\n", "top level must be a map")
config("top_level_scalar", "hello\n", "top level must be a map")
config("unknown_section", "optimiser:\n  plugin: simplex\n", "did you mean 'optimizer'")
config("unknown_key", "optimizer:\n  plugin: simplex\n  max_iteraton: 3\n", "max_iteraton")
config("seed_text", "seed: abc\n", "c.yaml:1:7")
config("seed_negative", "seed: -1\n", "seed")
config("seed_list", "seed: [1, 2]\n", "c.yaml:1:7")
config("output_dir_empty", 'output_dir: ""\n', "output_dir")
config("output_dir_map", "output_dir: {a: 1}\n", "output_dir")
config("base_missing", "base: nothing-here.yaml\n", "nothing-here.yaml")
config("base_list", "base: [a.yaml]\n", "base")
config("base_self_cycle", "base: c.yaml\n", "cycle")
config("alias_bomb",
       "a: &a [x, x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
       "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
       "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]\nf: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]\n"
       "g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]\nh: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]\n",
       "aliases")
config("deep_nesting", "x: " + "[" * 200 + "]" * 200 + "\n", "c.yaml:")
config("deep_nesting_maps", "x:\n" + "".join("  " * (i + 1) + f"k{i}:\n" for i in range(80)), "nested deeper")
config("binary_garbage", "\x00\x01\x02\xff\xfe seed", "c.yaml")
config("unknown_heuristic", "heuristic: smith2019\n", "smith2018")
config("unknown_optimizer", "optimizer: simplx\n", "simplex")
config("unknown_tour", "tour:\n  plugin: two_op\n", "two_opt")
config("unknown_backend", "backend: gpu\n", "backend")
config("heuristic_list", "heuristic: [smith2018]\n", "heuristic")
config("optimizer_plugin_list", "optimizer:\n  plugin: [simplex]\n", "plugin")
config("optimizer_param_type", "optimizer:\n  plugin: simplex\n  max_time_s: soon\n", "max_time_s")
config("optimizer_param_negative", "optimizer:\n  plugin: simplex\n  max_time_s: -5\n", "max_time_s")
config("plugins_not_map", "plugins: [a]\n", "plugins")
config("plugins_unknown_key", "plugins:\n  path: [x]\n", "did you mean 'paths'")
config("plugins_paths_map", "plugins:\n  paths: {a: 1}\n", "paths")
config("camera_unknown_preset", "camera:\n  preset: canon-5d\n", "preset")
config("camera_huge_sensor", "camera:\n  sensor_width_mm: 3600\n", "sensor_width_mm")
config("camera_tiny_focal", "camera:\n  focal_length_mm: 0.01\n", "field of view")
config("camera_huge_focal", "camera:\n  focal_length_mm: 50000\n", "focal_length_mm")
config("camera_huge_width_px", "camera:\n  width_px: 10000000\n", "width_px")
config("camera_negative_height", "camera:\n  height_px: -3\n", "height_px")
config("camera_nan", "camera:\n  focal_length_mm: .nan\n", "focal_length_mm")
config("altitude_above_ceiling", "initial_views:\n  altitude_m: 10000\n", "ceiling")
config("altitude_zero", "initial_views:\n  altitude_m: 0\n", "altitude_m")
config("pattern_unknown", "initial_views:\n  pattern: spiral\n", "pattern")
config("count_with_nadir_grid", "initial_views:\n  count: 10\n", "count")
config("count_huge", "initial_views:\n  pattern: uniform\n  count: 100000000\n", "count")
config("overlap_above_one", "initial_views:\n  forward_overlap: 1.5\n", "forward_overlap")
config("geofence_min_distance", "airspace:\n  geofence_file: fence.geojson\n", "geofence_file")
config("airspace_model_unknown", "airspace:\n  model: sphere\n", "model")
config("ceiling_below_floor", "airspace:\n  ceiling_above_ground_m: 1\n  floor_above_ground_m: 5\n", "ceiling")
config("min_distance_huge", "airspace:\n  min_distance_m: 1e9\n", "min_distance_m")
config("sampling_density_text", "sampling:\n  density_per_m2: lots\n", "density_per_m2")
config("sampling_density_negative", "sampling:\n  density_per_m2: -1\n", "density_per_m2")
config("engine_hmax_inf", "engine:\n  h_max: .inf\n", "h_max")
config("engine_pitch_range", "engine:\n  min_pitch_deg: -200\n", "min_pitch_deg")
config("proxy_source_unknown", "proxy:\n  source: lidar\n", "source")
config("proxy_missing_file", "proxy:\n  source: mesh\n  path: missing.obj\n", "missing.obj")
config("proxy_path_directory", "proxy:\n  source: mesh\n  path: adir\n", "adir")
config("scene_unknown_preset", "scene:\n  preset: atlantis\n", "preset")
config("flights_speed_zero", "flights:\n  max_speed_mps: 0\n", "max_speed_mps")
config("flights_home_text", "flights:\n  home: somewhere\n", "home")
config("mission_format_unknown", "mission:\n  formats: [qgc, dxf]\n", "dxf")
config("mission_flavour_unknown", "mission:\n  flavour: inav\n", "flavour")
config("mission_origin_lat", "mission:\n  geodetic_origin: {lat: 123, lon: 8, h: 400}\n", "lat")
config("mission_origin_height_in_space", "mission:\n  geodetic_origin: {lat: 47, lon: 8, h: 4.2e62}\n",
       "parameter 'h'")
config("trajectory_spacing_zero", "trajectory:\n  sample_spacing_m: 0\n", "sample_spacing_m")
for c in CASES:
    if c["name"] == "config.proxy_path_directory":
        c["mkdirs"] = ("adir",)

# --set overrides
def override(name, value, expect):
    case("config", "set_" + name, ["plan", "--set", value, "-o", "{d}/out"], 2, expect)


override("no_equals", "seed", "--set")
override("empty_key", "=1", "--set")
override("empty_part", "optimizer..plugin=simplex", "--set")
override("bad_yaml", "seed=[1", "--set")
override("unknown_section", "nothing.x=1", "nothing")
override("unknown_key", "optimizer.nope=1", "nope")
override("unclosed_quote", 'output_dir="abc', "--set")
override("wrong_type", "sampling.density_per_m2=abc", "density_per_m2")
case("config", "missing_config_file", ["plan", "-c", "{d}/nope.yaml", "-o", "{d}/out"], 2, "nope.yaml")
case("config", "config_is_directory", ["plan", "-c", "{d}", "-o", "{d}/out"], 2, "directory")
case("config", "unknown_option", ["plan", "--frobnicate"], 2, "")
case("config", "unknown_command", ["frobnicate"], 2, "")

# --- output paths ----------------------------------------------------------------------------
case("output", "is_a_file", ["plan", "-o", "{d}/file"], 2, "file", {"file": "x"})
case("output", "parent_is_a_file", ["plan", "-o", "{d}/file/sub"], 2, "file/sub", {"file": "x"})
case("output", "holds_user_data", ["plan", "-o", "{d}/data"], 2, "data", {"data/notes.txt": "mine"})
case("output", "unwritable_parent", ["plan", "-o", "/proc/reconplan-out"], 2, "reconplan-out")
case("output", "export_missing_plan", ["export", "{d}/nothing"], 2, "nothing")
case("output", "export_plan_is_file", ["export", "{d}/file"], 2, "file", {"file": "x"})

# Every command that writes a directory (plan, evaluate, proxy, export) stages it and replaces an
# existing one only if it holds an earlier output of that command; it never replaces one holding
# its own input, and leaves no lock file or staging directory behind.
OFF_CUBE = "OFF\n8 12 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n" \
           "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n"
EXPORT_PLAN = {"plan/summary.json": "{}", "plan/views.csv": "x,y,z,yaw_deg,pitch_deg\n0,0,10,0,-90\n",
               "plan/trajectory.json": '{"format": "reconplan-trajectory", "version": 1, "home": [0, 0, 0], '
                                       '"distance_m": 0, "duration_s": 0, "images": 0, "flights": []}'}
case("output", "proxy_holds_user_data", ["proxy", "--input", "{d}/m.off", "-o", "{d}/data"], 2, "data",
     {"m.off": OFF_CUBE, "data/notes.txt": "mine"})
case("output", "proxy_output_holds_input", ["proxy", "--input", "{d}/out/m.off", "-o", "{d}/out"], 2, "holds the input",
     {"out/m.off": OFF_CUBE, "out/proxy.json": "{}"})
case("output", "proxy_rerun_control", ["proxy", "--input", "{d}/m.off", "-o", "{d}/out"], 0, "",
     {"m.off": OFF_CUBE, "out/proxy.json": "{}", "out/stale.ply": "old"}, absent=("out/stale.ply", ".out.lock", ".out.incomplete"))
case("output", "export_over_plan", ["export", "{d}/plan", "-o", "{d}/plan"], 2, "holds the plan directory", EXPORT_PLAN)
case("output", "export_holds_user_data", ["export", "{d}/plan", "-o", "{d}/data"], 2, "data",
     dict(EXPORT_PLAN, **{"data/notes.txt": "mine"}))
case("output", "export_rerun_control", ["export", "{d}/plan"], 0, "",
     dict(EXPORT_PLAN, **{"plan/export/summary.json": "{}", "plan/export/stale.kml": "old"}),
     absent=("plan/export/stale.kml", "plan/.export.lock", "plan/.export.incomplete"))
case("output", "evaluate_holds_user_data", ["evaluate", "--views", "{d}/v.csv", "-o", "{d}/data"], 2, "data",
     {"v.csv": "x,y,z,yaw_deg,pitch_deg\n0,0,40,0,-90\n", "data/notes.txt": "mine"})
case("output", "evaluate_over_plan", ["evaluate", "{d}/plan", "-o", "{d}/plan"], 2, "holds the plan directory",
     dict(EXPORT_PLAN, **{"plan/config.yaml": "seed: 1\n"}))

# --- meshes: `reconplan proxy --input FILE` ---------------------------------------------------
def mesh(name, filename, content, expect, rc=2, extra=()):
    case("mesh", name, ["proxy", "--input", "{d}/" + filename, "-o", "{d}/out", *extra], rc, expect,
         {filename: content})


CUBE_V = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
mesh("off_empty", "m.off", "", "m.off")
mesh("off_not_off", "m.off", "PLY\n3 1 0\n", "m.off")
mesh("off_no_counts", "m.off", "OFF\n", "m.off")
mesh("off_negative_counts", "m.off", "OFF\n-3 1 0\n", "m.off")
mesh("off_huge_counts", "m.off", "OFF\n9223372036854775807 9223372036854775807 0\n0 0 0\n", "m.off")
mesh("off_count_overflow", "m.off", "OFF\n99999999999999999999 1 0\n", "m.off")
mesh("off_too_few_vertices", "m.off", "OFF\n8 1 0\n0 0 0\n1 0 0\n3 0 1 2\n", "m.off")
mesh("off_too_many_vertices", "m.off", "OFF\n3 1 0\n" + CUBE_V + "3 0 1 2\n", "m.off")
mesh("off_bad_index", "m.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "m.off:6")
mesh("off_negative_index", "m.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", "m.off:6")
mesh("off_nan_vertex", "m.off", "OFF\n3 1 0\nnan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "m.off:3")
mesh("off_outlier_vertex", "m.off", "OFF\n3 1 0\n1e30 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "m.off:3")
mesh("off_text_vertex", "m.off", "OFF\n3 1 0\nx y z\n1 0 0\n0 1 0\n3 0 1 2\n", "m.off:3")
mesh("off_face_two_vertices", "m.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "m.off:6")
mesh("off_face_short", "m.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", "m.off:6")
mesh("off_no_faces", "m.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "m.off")
mesh("off_degenerate_only", "m.off", "OFF\n3 1 0\n0 0 0\n0 0 0\n0 0 0\n3 0 1 2\n", "m.off")
mesh("obj_empty", "m.obj", "", "m.obj")
mesh("obj_bad_vertex", "m.obj", "v 1 2\nf 1 1 1\n", "m.obj:1")
mesh("obj_text_vertex", "m.obj", "v a b c\n", "m.obj:1")
mesh("obj_index_zero", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "m.obj:4")
mesh("obj_index_beyond", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "m.obj:4")
mesh("obj_index_huge", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n", "m.obj:4")
mesh("obj_negative_beyond", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -9\n", "m.obj:4")
mesh("obj_face_two", "m.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "m.obj:3")
mesh("obj_inf_vertex", "m.obj", "v inf 0 0\n", "m.obj:1")
mesh("obj_outlier", "m.obj", "v 0 0 1e30\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "m.obj:1")
mesh("obj_no_faces", "m.obj", "v 0 0 0\nv 1 0 0\n", "m.obj")
mesh("obj_binary_garbage", "m.obj", "\x00\xff\x13\x37" * 64, "m.obj")
mesh("unknown_extension", "m.stl", "solid x\n", "m.stl")
case("mesh", "is_directory", ["proxy", "--input", "{d}/adir.obj", "-o", "{d}/out"], 2, "adir.obj", mkdirs=("adir.obj",))
case("mesh", "missing", ["proxy", "--input", "{d}/none.obj", "-o", "{d}/out"], 2, "none.obj")
case("mesh", "plan_mesh_is_directory", ["plan", "--set", "proxy.source=mesh", "--set", "proxy.path={d}/adir.ply",
                                         "-o", "{d}/out"], 2, "adir.ply", mkdirs=("adir.ply",))

PLY_HEAD = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n" \
           "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
mesh("ply_no_magic", "m.ply", "format ascii 1.0\nend_header\n", "m.ply")
mesh("ply_no_end_header", "m.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "m.ply")
mesh("ply_no_format", "m.ply", "ply\nelement vertex 0\nend_header\n", "m.ply")
mesh("ply_bad_format", "m.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "m.ply")
mesh("ply_bad_type", "m.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", "m.ply")
mesh("ply_property_first", "m.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n", "m.ply")
mesh("ply_negative_count", "m.ply", "ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "m.ply")
mesh("ply_no_xyz", "m.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n", "m.ply")
mesh("ply_truncated_ascii", "m.ply", PLY_HEAD + "0 0 0\n1 0 0\n", "m.ply")
mesh("ply_bad_index", "m.ply", PLY_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "m.ply")
mesh("ply_float_count", "m.ply", PLY_HEAD + "0 0 0\n1 0 0\n0 1 0\n3.5 0 1 2\n", "m.ply")
mesh("ply_text_value", "m.ply", PLY_HEAD + "0 zero 0\n1 0 0\n0 1 0\n3 0 1 2\n", "m.ply")
mesh("ply_outlier", "m.ply", PLY_HEAD + "0 0 1e30\n1 0 0\n0 1 0\n3 0 1 2\n", "m.ply")
mesh("ply_huge_list", "m.ply", PLY_HEAD + "0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n", "m.ply")
mesh("ply_float_indices", "m.ply", PLY_HEAD.replace("uchar int", "uchar float") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "m.ply")
mesh("ply_face_no_list", "m.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
     "property float z\nelement face 1\nproperty int a\nend_header\n0 0 0\n1 0 0\n0 1 0\n1\n", "m.ply")


def binary_ply(header_elements, body):
    return "ply\nformat binary_little_endian 1.0\n" + header_elements + "end_header\n" + body


XYZ = "property float x\nproperty float y\nproperty float z\n"
FACE = "element face 1\nproperty list uchar int vertex_indices\n"
tri = "".join(struct.pack("<3f", *v).decode("latin-1") for v in [(0, 0, 0), (1, 0, 0), (0, 1, 0)])
face = (struct.pack("<B3i", 3, 0, 1, 2)).decode("latin-1")
mesh("ply_bin_truncated", "m.ply", binary_ply("element vertex 3\n" + XYZ + FACE, tri[:20]), "m.ply")
mesh("ply_bin_huge_count", "m.ply", binary_ply("element vertex 4000000000\n" + XYZ, tri), "m.ply")
mesh("ply_bin_propertyless_huge", "m.ply", binary_ply("element junk 9000000000000000000\nelement vertex 3\n" + XYZ + FACE,
                                                      tri + face), "", rc=0)
mesh("ply_bin_bad_index", "m.ply", binary_ply("element vertex 3\n" + XYZ + FACE, tri + struct.pack("<B3i", 3, 0, 1, 9).decode("latin-1")), "m.ply")
mesh("ply_bin_negative_index", "m.ply", binary_ply("element vertex 3\n" + XYZ + FACE, tri + struct.pack("<B3i", 3, 0, -1, 2).decode("latin-1")), "m.ply")
mesh("ply_bin_nan", "m.ply", binary_ply("element vertex 3\n" + XYZ + FACE, struct.pack("<3f", float("nan"), 0, 0).decode("latin-1") + tri[12:] + face), "m.ply")
mesh("ply_bin_big_endian_truncated", "m.ply", "ply\nformat binary_big_endian 1.0\nelement vertex 2\n" + XYZ + "end_header\n\x00\x00", "m.ply")
# controls: well-formed meshes end in a proxy
mesh("control_off_cube", "m.off", "OFF\n8 12 0\n" + CUBE_V + "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n"
     "3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n", "", rc=0)

# --- point clouds: `reconplan proxy --input cloud.ply` ----------------------------------------
def cloud(name, content, expect, rc=2):
    case("cloud", name, ["proxy", "--input", "{d}/c.ply", "--source", "point_cloud", "-o", "{d}/out"], rc, expect,
         {"c.ply": content})


def cloud_text(points, extra_props=""):
    head = f"ply\nformat ascii 1.0\nelement vertex {len(points)}\n" + XYZ + extra_props + "end_header\n"
    return head + "".join(" ".join(map(str, p)) + "\n" for p in points)


grid = [(x, y, 1.0 if 3 <= x <= 6 and 3 <= y <= 6 else 0.0) for x in range(10) for y in range(10)]
cloud("empty", cloud_text([]), "c.ply")
cloud("outlier_1e30", cloud_text(grid + [(5, 5, 1e30)]), "c.ply")
cloud("outlier_negative", cloud_text(grid + [(-1e20, 5, 0)]), "c.ply")
cloud("nan_point", cloud_text(grid + [("nan", 1, 1)]), "c.ply")
cloud("inf_point", cloud_text(grid + [(1, "inf", 1)]), "c.ply")
cloud("truncated", cloud_text(grid)[:-40], "c.ply")
cloud("text_coordinate", cloud_text(grid[:5] + [("a", 1, 1)]), "c.ply")
cloud("no_z", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n", "c.ply")
cloud("binary_truncated", binary_ply("element vertex 100\n" + XYZ, tri), "c.ply")
cloud("binary_huge", binary_ply("element vertex 18446744073709551615\n" + XYZ, tri), "c.ply")
cloud("single_point", cloud_text([(1, 1, 1)]), "c.ply")
cloud("all_same_point", cloud_text([(1, 1, 1)] * 50), "c.ply")
cloud("collinear", cloud_text([(x, 0, 0) for x in range(50)]), "c.ply")
case("cloud", "is_directory", ["proxy", "--input", "{d}/adir.ply", "--source", "point_cloud", "-o", "{d}/out"], 2,
     "adir.ply", mkdirs=("adir.ply",))
case("cloud", "wrong_extension", ["proxy", "--input", "{d}/c.xyz", "--source", "point_cloud", "-o", "{d}/out"], 2,
     "c.xyz", {"c.xyz": "1 2 3\n"})

# --- CityJSON: `reconplan proxy --input city.json` ---------------------------------------------
def city(name, content, expect, rc=2):
    case("cityjson", name, ["proxy", "--input", "{d}/city.json", "-o", "{d}/out"], rc, expect, {"city.json": content})


CJ = '{"type": "CityJSON", "version": "1.1", "transform": {"scale": [1,1,1], "translate": [0,0,0]}, '
city("empty", "", "city.json")
city("not_json", "this is not json", "city.json")
city("json_array", "[1, 2, 3]", "city.json")
city("wrong_type", '{"type": "FeatureCollection"}', "city.json")
city("no_vertices", CJ + '"CityObjects": {}}', "city.json")
city("vertices_not_array", CJ + '"CityObjects": {}, "vertices": "many"}', "city.json")
city("vertex_short", CJ + '"CityObjects": {}, "vertices": [[1, 2]]}', "city.json")
city("vertex_text", CJ + '"CityObjects": {}, "vertices": [["a", 1, 2]]}', "city.json")
city("objects_not_object", CJ + '"CityObjects": [], "vertices": [[0,0,0]]}', "city.json")
city("no_buildings", CJ + '"CityObjects": {}, "vertices": [[0,0,0]]}', "city.json")
city("boundary_index_beyond", CJ + '"CityObjects": {"b": {"type": "Building", "geometry": [{"type": "MultiSurface", '
     '"lod": "2", "boundaries": [[[0, 1, 99]]]}]}}, "vertices": [[0,0,0],[1,0,0],[0,1,0]]}', "city.json")
city("boundary_negative", CJ + '"CityObjects": {"b": {"type": "Building", "geometry": [{"type": "MultiSurface", '
     '"lod": "2", "boundaries": [[[0, 1, -2]]]}]}}, "vertices": [[0,0,0],[1,0,0],[0,1,0]]}', "city.json")
city("boundary_text", CJ + '"CityObjects": {"b": {"type": "Building", "geometry": [{"type": "MultiSurface", '
     '"lod": "2", "boundaries": [[["a", 1, 2]]]}]}}, "vertices": [[0,0,0],[1,0,0],[0,1,0]]}', "city.json")
city("boundaries_string", CJ + '"CityObjects": {"b": {"type": "Building", "geometry": [{"type": "MultiSurface", '
     '"lod": "2", "boundaries": "none"}]}}, "vertices": [[0,0,0],[1,0,0],[0,1,0]]}', "city.json")
city("geometry_not_list", CJ + '"CityObjects": {"b": {"type": "Building", "geometry": 7}}, "vertices": [[0,0,0]]}',
     "city.json")
city("scale_zero", '{"type": "CityJSON", "version": "1.1", "transform": {"scale": [0,0,0], "translate": [0,0,0]}, '
     '"CityObjects": {}, "vertices": [[0,0,0]]}', "city.json")
city("transform_text", '{"type": "CityJSON", "version": "1.1", "transform": "x", '
     '"CityObjects": {}, "vertices": [[0,0,0]]}', "city.json")
city("vertex_outlier", CJ + '"CityObjects": {"b": {"type": "Building", "geometry": [{"type": "MultiSurface", '
     '"lod": "2", "boundaries": [[[0, 1, 2]]]}]}}, "vertices": [[0,0,0],[1,0,0],[0,1,1000000000000000000000]]}',
     "city.json")
city("number_overflow", CJ + '"CityObjects": {}, "vertices": [[0, 0, 1e400]]}', "city.json")
city("truncated", CJ + '"CityObjects": {"b": {"type": "Buil', "city.json")
# geometry templates: trees and furniture placed by GeometryInstance
CUBE_TEMPLATE = ('"geometry-templates": {"templates": [{"type": "MultiSurface", "lod": "1", "boundaries": '
                 '[[[0,3,2,1]],[[4,5,6,7]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]}], "vertices-templates": '
                 '[[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,1],[1,0,1],[1,1,1],[0,1,1]]}, ')
BUILDING = ('"b": {"type": "Building", "geometry": [{"type": "MultiSurface", "lod": "2", "boundaries": [[[0, 1, 2]]]}]}')
ID4 = "[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]"


def tree(template, reference, matrix):
    return ('"t": {"type": "SolitaryVegetationObject", "geometry": [{"type": "GeometryInstance", "template": '
            f'{template}, "boundaries": {reference}, "transformationMatrix": {matrix}}}]}}')


VERTS = '"vertices": [[0,0,0],[10,0,0],[0,10,5]]}'
city("instance_template_beyond", CJ + CUBE_TEMPLATE + '"CityObjects": {' + BUILDING + ", " + tree(3, "[0]", ID4) + "}, "
     + VERTS, "needs 'template'")
city("instance_without_templates", CJ + '"CityObjects": {' + BUILDING + ", " + tree(0, "[0]", ID4) + "}, " + VERTS,
     "needs 'template'")
city("instance_reference_beyond", CJ + CUBE_TEMPLATE + '"CityObjects": {' + BUILDING + ", " + tree(0, "[7]", ID4) +
     "}, " + VERTS, "reference point")
city("instance_matrix_short", CJ + CUBE_TEMPLATE + '"CityObjects": {' + BUILDING + ", " + tree(0, "[0]", "[1, 0, 0]") +
     "}, " + VERTS, "16 numbers")
city("instance_matrix_projective", CJ + CUBE_TEMPLATE + '"CityObjects": {' + BUILDING + ", " +
     tree(0, "[0]", "[1,0,0,0, 0,1,0,0, 0,0,1,0, 1,0,0,1]") + "}, " + VERTS, "affine")
city("templates_not_object", CJ + '"geometry-templates": [], "CityObjects": {' + BUILDING + "}, " + VERTS,
     "'geometry-templates' needs")
city("control_instance", CJ + CUBE_TEMPLATE + '"CityObjects": {' + BUILDING + ", " + tree(0, "[1]", ID4) + "}, " +
     VERTS, "", rc=0)


# CityJSONSeq: a header line, then one CityJSONFeature per line
def city_seq(name, lines, expect, rc=2):
    case("cityjson", name, ["proxy", "--input", "{d}/city.city.jsonl", "-o", "{d}/out"], rc, expect,
         {"city.city.jsonl": "\n".join(lines) + "\n"})


SEQ_HEADER = CJ + '"CityObjects": {}, "vertices": []}'
FEATURE = ('{"type": "CityJSONFeature", "id": "b", "CityObjects": {' + BUILDING + '}, '
           '"vertices": [[0,0,0],[10,0,0],[0,10,5]]}')
city_seq("seq_bad_line", [SEQ_HEADER, FEATURE, '{"type": "CityJSONFeature", "CityObj'], "city.city.jsonl: line 3")
city_seq("seq_duplicate_object", [SEQ_HEADER, FEATURE, FEATURE], "'b' is in two features")
city_seq("seq_not_a_feature", [SEQ_HEADER, '{"type": "Feature", "geometry": null}'], "line 2: not a CityJSONFeature")
city_seq("seq_index_beyond_feature", [SEQ_HEADER, FEATURE, FEATURE.replace('"b"', '"c"').replace("[[[0, 1, 2]]]", "[[[0, 1, 3]]]")],
         "line 3: object c: vertex index 3 out of range (the feature has 3 vertices")
city_seq("control_seq", [SEQ_HEADER, FEATURE], "", rc=0)
case("cityjson", "is_directory", ["proxy", "--input", "{d}/adir.json", "-o", "{d}/out"], 2, "adir.json",
     mkdirs=("adir.json",))
case("cityjson", "plan_is_directory", ["plan", "--set", "proxy.source=cityjson", "--set", "proxy.path={d}/adir.json",
                                       "-o", "{d}/out"], 2, "adir.json", mkdirs=("adir.json",))

# --- rasters (GDAL): `reconplan proxy --input dsm.tif` ------------------------------------------
def raster(name, filename, content, expect, rc=2):
    case("raster", name, ["proxy", "--input", "{d}/" + filename, "--source", "dsm", "-o", "{d}/out"], rc, expect,
         {filename: content})


raster("empty_tif", "dsm.tif", "", "dsm.tif")
raster("text_tif", "dsm.tif", "not a tiff at all\n", "dsm.tif")
raster("truncated_tif_header", "dsm.tif", "II*\x00\x08\x00\x00\x00", "dsm.tif")
raster("big_endian_garbage", "dsm.tif", "MM\x00*" + "\xff" * 100, "dsm.tif")
raster("asc_bad_header", "dsm.asc", "ncols x\nnrows 2\n", "dsm.asc")
raster("asc_zero_size", "dsm.asc", "ncols 0\nnrows 0\nxllcorner 0\nyllcorner 0\ncellsize 1\n", "dsm.asc")
raster("asc_all_nodata", "dsm.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n"
       "-9999 -9999\n-9999 -9999\n", "dsm.asc")
raster("asc_negative_cell_control", "dsm.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize -1\n1 2\n3 4\n", "",
       rc=0)  # GDAL reads it as a flipped raster
raster("unknown_format", "dsm.xyz123", "1 2 3\n", "dsm.xyz123")
case("raster", "missing", ["proxy", "--input", "{d}/none.tif", "-o", "{d}/out"], 2, "none.tif")
case("raster", "is_directory", ["proxy", "--input", "{d}/adir.tif", "-o", "{d}/out"], 2, "adir.tif",
     mkdirs=("adir.tif",))

# --- geofences (GeoJSON): `reconplan plan` with a height_map airspace reads airspace.geofence_file --
def geofence(name, content, expect, rc=2):
    case("geofence", name, ["plan", "--set", "airspace.model=height_map", "--set", "airspace.geofence_file={d}/fence.geojson",
                            "--set", "optimizer=none", "--set", "tour=none", "-o", "{d}/out"], rc, expect,
         {"fence.geojson": content})


FC = '{"type": "FeatureCollection", "features": [%s]}'
INC = '{"type": "Feature", "properties": {"kind": "include"}, "geometry": %s}'
geofence("empty_file", "", "fence.geojson")
geofence("not_json", "kind: include\n", "fence.geojson")
geofence("top_level_array", "[]", "FeatureCollection")
geofence("no_features", '{"type": "FeatureCollection"}', "FeatureCollection")
geofence("feature_number", FC % "5", "feature 0")
geofence("no_kind", FC % '{"type": "Feature", "properties": {}, "geometry": null}', "kind")
geofence("geometry_string", FC % (INC % '"Polygon"'), "Polygon or MultiPolygon")
geofence("no_coordinates", FC % (INC % '{"type": "Polygon"}'), "coordinates")
geofence("coordinates_number", FC % (INC % '{"type": "Polygon", "coordinates": 5}'), "coordinates")
geofence("ring_number", FC % (INC % '{"type": "Polygon", "coordinates": [5]}'), "ring")
geofence("multipolygon_of_rings", FC % (INC % '{"type": "MultiPolygon", "coordinates": [[[0, 0], [1, 0], [0, 1]]]}'),
         "[x, y] numbers")
geofence("two_point_ring", FC % (INC % '{"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 0]]]}'), "three")
geofence("text_coordinate", FC % (INC % '{"type": "Polygon", "coordinates": [[[0, 0], [1, "x"], [0, 1]]]}'),
         "[x, y] numbers")

# The area of interest (proxy.area_of_interest) is GeoJSON too: the same `plan` reads it.
def area_of_interest(name, content, expect, rc=2):
    case("geofence", "aoi_" + name, ["plan", "--set", "proxy.area_of_interest={d}/aoi.geojson", "--set", "optimizer=none",
                                     "--set", "tour=none", "-o", "{d}/out"], rc, expect, {"aoi.geojson": content})


area_of_interest("number_overflow", '{"type": "Polygon", "coordinates": [[[0, 0], [1e400, 0], [0, 1]]]}', "aoi.geojson")
area_of_interest("type_number", '{"type": 5}', "aoi.geojson")
area_of_interest("deep_collections", '{"type": "GeometryCollection", "geometries": [' * 40 + "]}" * 40, "nested deeper")
area_of_interest("no_polygon", '{"type": "FeatureCollection", "features": []}', "no Polygon")

# --- view files: `reconplan render --views FILE` reads them before anything else ---------------
def views(name, filename, content, expect, rc=2):
    case("views", name, ["render", "--views", "{d}/" + filename, "-o", "{d}/out"], rc, expect, {filename: content})


H = "x,y,z,yaw_deg,pitch_deg\n"
views("csv_empty", "v.csv", "", "v.csv")
views("csv_no_header", "v.csv", "1,2,3,4,5\n", "v.csv:1")
views("csv_missing_column", "v.csv", "x,y,z,yaw_deg\n1,2,3,4\n", "v.csv:1")
views("csv_short_row", "v.csv", H + "1,2,3\n", "v.csv:2")
views("csv_long_row", "v.csv", H + "1,2,3,4,5,6\n", "v.csv:2")
views("csv_text", "v.csv", H + "1,two,3,4,5\n", "v.csv:2")
views("csv_empty_field", "v.csv", H + "1,,3,4,5\n", "v.csv:2")
views("csv_nan", "v.csv", H + "nan,2,3,4,5\n", "v.csv:2")
views("csv_inf", "v.csv", H + "1,2,inf,4,5\n", "v.csv:2")
views("csv_pitch_out_of_range", "v.csv", H + "1,2,3,4,95\n", "v.csv:2")
views("csv_float_overflow", "v.csv", H + "1e39,2,3,0,-90\n", "v.csv:2")
views("csv_huge_coordinate", "v.csv", H + "1,2,1e20,0,-90\n", "v.csv:2")
views("csv_double_overflow", "v.csv", H + "1e400,2,3,0,-90\n", "v.csv:2")
views("csv_binary", "v.csv", "\x00\x01\x02\x03\xff\xfe", "v.csv")
views("json_empty", "v.json", "", "v.json")
views("json_invalid", "v.json", '{"views": [', "v.json")
views("json_array_top", "v.json", "[]", "v.json")
views("json_views_object", "v.json", '{"views": {}}', "v.json")
views("json_view_number", "v.json", '{"views": [1]}', "v.json")
views("json_missing_key", "v.json", '{"views": [{"x": 1, "y": 2, "z": 3, "yaw_deg": 0}]}', "v.json")
views("json_string_value", "v.json", '{"views": [{"x": "1", "y": 2, "z": 3, "yaw_deg": 0, "pitch_deg": 0}]}', "v.json")
views("json_null_value", "v.json", '{"views": [{"x": null, "y": 2, "z": 3, "yaw_deg": 0, "pitch_deg": 0}]}', "v.json")
views("json_huge", "v.json", '{"views": [{"x": 1e300, "y": 2, "z": 3, "yaw_deg": 0, "pitch_deg": -90}]}', "v.json")
views("json_pitch", "v.json", '{"views": [{"x": 1, "y": 2, "z": 3, "yaw_deg": 0, "pitch_deg": -91}]}', "v.json")
views("json_deep", "v.json", "[" * 100000 + "]" * 100000, "v.json")
views("unknown_extension", "v.txt", H, "v.txt")
# found by fuzz_views: a number beyond double is nlohmann's out_of_range 406, not a parse_error
views("json_number_overflow", "v.json", '{"views": [{"x": 1e400, "y": 2, "z": 3, "yaw_deg": 0, "pitch_deg": 0}]}',
      "v.json")
case("views", "is_directory", ["render", "--views", "{d}/adir.csv", "-o", "{d}/out"], 2, "adir.csv",
     mkdirs=("adir.csv",))
case("views", "missing", ["render", "--views", "{d}/none.csv", "-o", "{d}/out"], 2, "none.csv")

# --- trajectories: `reconplan export PLAN_DIR` --------------------------------------------------
GOOD_VIEWS = H + "0,0,10,0,-90\n1,0,10,0,-90\n"


def trajectory(name, content, expect, rc=2, views_csv=GOOD_VIEWS):
    files = {"plan/trajectory.json": content}
    if views_csv is not None:
        files["plan/views.csv"] = views_csv
    case("trajectory", name, ["export", "{d}/plan", "-o", "{d}/export"], rc, expect, files)


T = '{"format": "reconplan-trajectory", "version": 1, "home": [0, 0, 0], "distance_m": 0, "duration_s": 0, ' \
    '"images": 0, "flights": []'
trajectory("empty", "", "trajectory.json")
trajectory("not_json", "{", "trajectory.json")
trajectory("array", "[]", "trajectory.json")
trajectory("string", '"trajectory"', "trajectory.json")
trajectory("no_format", '{"flights": []}', "trajectory.json")
trajectory("flights_string", '{"format": "reconplan-trajectory", "version": 1, "home": [0,0,0], "flights": "x"}',
           "trajectory.json")
trajectory("home_short", '{"format": "reconplan-trajectory", "version": 1, "home": [0,0], "flights": []}',
           "trajectory.json")
trajectory("geofence_string", T + ', "geofence_enu": "everywhere"}', "geofence_enu")
trajectory("geofence_empty_object", T + ', "geofence_enu": {}}', "geofence_enu")
trajectory("geofence_min_short", T + ', "geofence_enu": {"min": [0, 0], "max": [1, 1, 1]}}', "geofence_enu")
trajectory("geofence_text_numbers", T + ', "geofence_enu": {"min": ["a", 0, 0], "max": [1, 1, 1]}}', "geofence_enu")
trajectory("geofence_array", T + ', "geofence_enu": [0, 1]}', "geofence_enu")
trajectory("camera_string", T + ', "camera": "nex7"}', "camera")
trajectory("camera_bad_type", T + ', "camera": {"focal_length_mm": "long"}}', "trajectory.json")
trajectory("camera_zero_focal", T + ', "camera": {"focal_length_mm": 0}}', "focal_length_mm")
trajectory("origin_missing_lat", T + ', "geodetic_origin": {"lon": 8}}', "trajectory.json")
trajectory("origin_lat_text", T + ', "geodetic_origin": {"lat": "north", "lon": 8}}', "trajectory.json")
trajectory("speed_string", T + ', "max_speed_mps": "fast"}', "trajectory.json")
trajectory("no_views", T + "}", "views", views_csv=None)
trajectory("flight_not_object", '{"format": "reconplan-trajectory", "version": 1, "home": [0,0,0], "flights": [7]}',
           "trajectory.json")
# A whole one-flight trajectory inside its airspace box, and the same with one number a plan cannot
# have written: a mission made from it would fly where nobody planned (a waypoint at x = 1e300 was
# exported as latitude 0, longitude 98.54 with a NaN speed).
FLIGHT = ('{"format": "reconplan-trajectory", "version": 1, "home": [0, 0, 5], "distance_m": 22, "duration_s": 30,'
          ' "images": 2, "geofence_enu": {"min": [-50, -50, 2], "max": [50, 50, 120]}, "flights": [{"views": [0, 1],'
          ' "distance_m": 22, "duration_s": 30, "images": 2, "waypoints": [%s], "samples": [%s]}]}')
WAYPOINT = '{"kind": "%s", "position": %s, "yaw_deg": 0, "pitch_deg": -90, "view": %d}'


def flight(home="[0, 0, 5]", view1="[1, 0, 10]", view_index=1, sample_distance=1):
    waypoints = ", ".join([WAYPOINT % ("home", home, -1), WAYPOINT % ("view", "[0, 0, 10]", 0),
                           WAYPOINT % ("view", view1, view_index), WAYPOINT % ("home", home, -1)])
    samples = "[0, 0, 5, 0, -90, 0, -1], [0, 0, 10, 0, -90, %s, 0]" % sample_distance
    return FLIGHT % (waypoints, samples)


trajectory("one_flight_control", flight(), "", rc=0)
trajectory("waypoint_far_outside_box", flight(view1="[3e6, 0, 10]"), "outside the plan's airspace box")
trajectory("waypoint_at_1e300", flight(view1="[1e300, 0, 10]"), "beyond +-1e8 m")
trajectory("waypoint_above_box", flight(view1="[1, 0, 500]"), "waypoint 3 at (1, 0, 500)")
trajectory("home_waypoint_outside_box", flight(home="[0, 80, 5]"), "waypoint 1 at (0, 80, 5)")
trajectory("view_index_out_of_range", flight(view_index=5), "refers to view 5 of 2")
trajectory("sample_negative_distance", flight(sample_distance=-3), "distance_m = -3")
trajectory("view_outside_box", flight(), "view 1 at (1, 0, 300)", views_csv=H + "0,0,10,0,-90\n1,0,300,0,-90\n")
# georeference.json beside a valid trajectory: values whose checks name config keys (found by
# fuzz_plan_files: a ConfigError about mission.vertical_datum escaped for a datum read from the file).
GEOREF = ('{"format": "reconplan-georeference", "version": 1, "kind": "tangent_plane", '
          '"geodetic_origin": {"lat": %s, "lon": 8.54, "h": 410}, "vertical_datum_option": "%s"}')
for name, lat, datum, expect in [("georeference_control", "47.37", "auto", ""),
                                 ("georeference_bad_datum", "47.37", "uto", "georeference.json: a value"),
                                 ("georeference_lat_95", "95", "auto", "georeference.json: a value"),
                                 ("georeference_lat_text", '"north"', "auto", "georeference.json: missing or malformed")]:
    case("trajectory", name, ["export", "{d}/plan", "-o", "{d}/export"], 0 if name.endswith("control") else 2, expect,
         {"plan/trajectory.json": flight(), "plan/views.csv": GOOD_VIEWS, "plan/georeference.json": GEOREF % (lat, datum)})
# Values whose checks name config keys (camera.*, flights.*, mission.geodetic_origin) but come from
# the plan's file: input errors naming trajectory.json (found by fuzz_plan_files in CI's fuzz stage).
trajectory("gimbal_range_empty", T + ', "details": {"gimbal": {"min_pitch_deg": -90, "max_pitch_deg": -90}}}',
           "trajectory.json: a value the plan cannot have written")
trajectory("old_origin_lat_95", T + ', "geodetic_origin": {"lat": 95, "lon": 8}}', "trajectory.json: a value")
trajectory("old_origin_h_4e62", T + ', "geodetic_origin": {"lat": 47, "lon": 8, "h": 4.2e62}}',
           "trajectory.json: a value")
case("trajectory", "plan_dir_is_file", ["export", "{d}/f"], 2, "f", {"f": "x"})
case("trajectory", "trajectory_is_directory", ["export", "{d}/plan"], 2, "trajectory.json",
     {"plan/views.csv": GOOD_VIEWS}, mkdirs=("plan/trajectory.json",))

# --- plan directories read by `reconplan report` ------------------------------------------------
def report(name, summary, expect, rc=2):
    case("report", name, ["report", "{d}/plan"], rc, expect, {"plan/summary.json": summary})


report("summary_array", "[1]", "expected a JSON object")
report("summary_not_json", "{", "summary.json")
report("engine_number_control", '{"results": {"engine": 5}}', "", rc=0)  # a figure it only displays: default
report("georeference_number", '{"results": {"proxy": {"georeference": 5}}}', "summary.json")
report("georeference_epsg_text", '{"results": {"proxy": {"georeference": {"known": true, "epsg": "x"}}}}',
       "summary.json")
report("origin_lat_text", '{"config": {"mission": {"geodetic_origin": {"lat": "north"}}}}', "summary.json")
report("origin_lat_95", '{"config": {"mission": {"geodetic_origin": {"lat": 95, "lon": 8}}}}',
       "a value the plan cannot have written")
# fuzz_report's out-of-memory finding: a height that left the map layer's graticule without extent.
report("origin_height_4e62", '{"config": {"mission": {"geodetic_origin": {"lat": 23.37, "lon": 4.58, "h": 4.2e62}}}}',
       "geodetic_origin.h")
case("report", "no_summary", ["report", "{d}/plan"], 2, "summary.json", {"plan/views.csv": GOOD_VIEWS})

# --- plugins ------------------------------------------------------------------------------------
def plugin_paths(name, files, entry, expect, rc=2, mkdirs=()):
    case("plugin", name, ["plan", "--set", "plugins.paths=[" + entry + "]", "--set", "optimizer=ghost",
                          "-o", "{d}/out"], rc, expect, files, mkdirs)


plugin_paths("text_file", {"reconplan_optimizer_ghost.so": "not a library"}, "{d}/reconplan_optimizer_ghost.so",
             "reconplan_optimizer_ghost.so")
plugin_paths("directory_with_text", {"p/reconplan_optimizer_ghost.so": "text"}, "{d}/p", "reconplan_optimizer_ghost.so")
plugin_paths("missing_path", {}, "{d}/nowhere", "nowhere")
plugin_paths("libm", {}, "/lib/x86_64-linux-gnu/libm.so.6", "libm.so.6")
case("plugin", "unknown_optimizer_lists_available", ["plan", "--set", "optimizer=ghost", "-o", "{d}/out"], 2, "simplex")
case("plugin", "plugins_info_unknown", ["plugins", "ghost"], 2, "ghost")


# --- the checks -------------------------------------------------------------------------------
def run_case(reconplan, c):
    d = tempfile.mkdtemp(prefix="reconplan-catalogue-")
    try:
        for rel, text in c["files"].items():
            path = os.path.join(d, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "wb") as f:
                f.write(text.encode("latin-1") if isinstance(text, str) else text)
        for rel in c["mkdirs"]:
            os.makedirs(os.path.join(d, rel), exist_ok=True)
        args = [a.replace("{d}", d) for a in c["args"]]
        env = dict(os.environ, OMP_NUM_THREADS="1")
        try:
            p = subprocess.run([reconplan, "-q", *args], cwd=d, env=env, capture_output=True, timeout=c["timeout"])
        except subprocess.TimeoutExpired:
            return f"timed out after {c['timeout']} s (a hang?)"
        err = p.stderr.decode("utf-8", "replace")
        problems = []
        if p.returncode < 0:
            problems.append(f"killed by signal {-p.returncode}")
        if p.returncode != c["rc"]:
            problems.append(f"exit code {p.returncode}, expected {c['rc']}")
        for bad in ("internal error", "terminate called", "Assertion", "runtime error:", "AddressSanitizer",
                    "LeakSanitizer"):
            if bad in err:
                problems.append(f"stderr has '{bad}'")
        error_lines = [l for l in err.splitlines() if "[error]" in l]
        if not error_lines:  # a command-line usage error, printed by CLI11 with a hint line
            error_lines = [l for l in err.splitlines() if l.strip() and not l.startswith("Run with --help")]
        if c["rc"] != 0:
            if len(error_lines) != 1:
                problems.append(f"{len(error_lines)} error lines, expected exactly one")
            elif c["expect"] and c["expect"].replace("{d}", d) not in error_lines[0]:
                problems.append(f"the error line does not name '{c['expect']}'")
        for rel in c["absent"]:
            if os.path.lexists(os.path.join(d, rel)):
                problems.append(f"{rel} exists after the run")
        if problems:
            return "; ".join(problems) + "\n    command: " + " ".join(args) + "\n    stderr: " + \
                   err.strip().replace("\n", "\n            ")[-1500:]
        return None
    finally:
        shutil.rmtree(d, ignore_errors=True)


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    if sys.argv[1] == "--list":
        for c in CASES:
            print(c["name"])
        print(f"{len(CASES)} cases", file=sys.stderr)
        return 0
    if sys.argv[1] == "--groups":  # CMake makes one CTest test per group from this list
        print(";".join(dict.fromkeys(c["group"] for c in CASES)))
        return 0
    reconplan, groups = os.path.abspath(sys.argv[1]), set(sys.argv[2:])
    selected = [c for c in CASES if not groups or c["group"] in groups]
    if not selected:
        print(f"no cases in groups {sorted(groups)}")
        return 2
    workers = max(2, os.cpu_count() or 2)
    with concurrent.futures.ThreadPoolExecutor(workers) as pool:
        results = list(pool.map(lambda c: (c, run_case(reconplan, c)), selected))
    failed = [(c, r) for c, r in results if r]
    for c, r in failed:
        print(f"FAIL {c['name']}: {r}")
    print(f"{len(selected) - len(failed)} of {len(selected)} cases passed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
