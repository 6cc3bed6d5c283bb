#!/usr/bin/env python3
"""Prints the optimize stage of a `reconplan plan` summary.json in a few lines: progress, where the
wall time went (scheduler activities, then the cuda backend's synchronisations, largest first) and
the device memory peak. Used by device_run.sh; works on any summary.json.

Usage: summarize_plan.py SUMMARY_JSON [LABEL]
"""
import csv
import json
import os
import sys


def read_history(csv_path):
    try:
        with open(csv_path) as f:
            rows = list(csv.DictReader(f))
        return [{k: float(v) for k, v in r.items()} for r in rows]
    except (OSError, ValueError):
        return []


def main():
    path = sys.argv[1]
    label = sys.argv[2] if len(sys.argv) > 2 else path
    with open(path) as f:
        summary = json.load(f)
    opt = summary.get("results", {}).get("optimize", {})
    details = opt.get("details", {})
    final = details.get("final", {})
    print(f"== {label}")
    print("  optimize {:.2f} s, {} iterations, {} rounds, mean set {:.2f}, {} independence, {}".format(
        details.get("wall_time_s", 0.0), opt.get("iterations", "?"), details.get("rounds", "?"),
        details.get("mean_set_size", 0.0), details.get("independence", "?"), opt.get("termination", "?")))
    print("  O {:.1f}, h>=h_max {:.2f} %, unseen {}".format(
        final.get("objective", 0.0), 100.0 * final.get("fraction_h_ge_hmax", 0.0), final.get("num_unseen", "?")))
    initial_views = summary.get("results", {}).get("initial_views", {}).get("views", "?")
    line = f"  views: {initial_views} initial, {opt.get('views', '?')} optimized"
    adaptations = details.get("adaptations", [])
    if adaptations:
        added = sum(a.get("added", 0) for a in adaptations)
        removed = sum(a.get("removed", 0) for a in adaptations)
        line += f" (adaptation: {len(adaptations)} rounds, {added} added, {removed} removed)"
    print(line)
    times = details.get("time_s", {})
    if times:
        print("  scheduler: " + ", ".join(f"{k} {v:.2f} s" for k, v in times.items()))
    history = read_history(os.path.join(os.path.dirname(path), "objective.csv"))
    marks = []
    for target in (0.9, 0.95, 0.97, 0.98):
        hit = next((h for h in history if h.get("fraction_h_ge_hmax", 0.0) >= target), None)
        if hit:
            marks.append(f"{100 * target:.0f} % at {hit['elapsed_s']:.1f} s")
    if marks:
        print("  reached: " + ", ".join(marks))
    stats = opt.get("backend_statistics", {})
    syncs = stats.get("synchronizations", {})
    rows = sorted(syncs.items(), key=lambda kv: -(kv[1]["wait_s"] + kv[1]["host_s"]))
    for name, e in rows[:12]:
        print("  sync {:<58} {:>7} x  wait {:7.3f} s  host {:7.3f} s".format(name, e["count"], e["wait_s"],
                                                                            e["host_s"]))
    kernels = stats.get("kernel_times", {})
    for name, e in sorted(kernels.items(), key=lambda kv: -kv[1]["gpu_s"])[:14]:
        print("  gpu  {:<58} {:>7} x  {:7.3f} s".format(name, e["count"], e["gpu_s"]))
    if stats:
        print("  device bytes peak {:.1f} MiB, candidates/s {:.0f}".format(
            stats.get("device_bytes_peak", 0) / 2**20, stats.get("candidates_per_second", 0.0)))
    memory = summary.get("stage_memory_mb", {})
    if memory:
        print("  host memory peak per stage (MiB): " + ", ".join(
            f"{k} {v.get('peak', v) if isinstance(v, dict) else v:.0f}" for k, v in memory.items()))
    stages = summary.get("stages", {})
    if stages:
        print("  stages: " + ", ".join(f"{k} {v:.2f}" for k, v in stages.items()) +
              " s; total {:.2f} s".format(summary.get("total_seconds", 0.0)))


if __name__ == "__main__":
    main()
