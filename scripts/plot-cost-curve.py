#!/usr/bin/env python3
"""Draws the district cost curve (docs/real-world-inputs.md, "District preset"): time and peak
memory of each plan stage against the district's area, log-log, one panel each, from the measured
figures in docs/cost-curve.csv. Writes an SVG that any browser opens (no plotting dependency).

The CSV has one row per (machine, backend, area): columns `machine`, `backend`, `area_km2`, then
`<stage>_s` for the stage times and `peak_host_gib` / `peak_device_gib` (empty where not measured).

Usage: scripts/plot-cost-curve.py [CSV] [-o SVG]     (defaults: docs/cost-curve.csv, docs/cost-curve.svg)
"""
import argparse
import csv
import math
import sys
from xml.sax.saxutils import escape

STAGES = ["proxy", "engine", "initial_views", "optimize", "tour", "trajectory", "total"]
COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#000000"]
PANEL_W, PANEL_H, MARGIN_L, MARGIN_R, MARGIN_T, MARGIN_B = 460, 330, 70, 20, 40, 50


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot-cost-curve: {path} has no rows")
    for column in ("machine", "backend", "area_km2"):
        if column not in rows[0]:
            sys.exit(f"plot-cost-curve: {path} has no column '{column}' (see --help)")
    return rows


def number(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if value > 0 and math.isfinite(value) else None


def decades(values):
    lo, hi = math.floor(math.log10(min(values))), math.ceil(math.log10(max(values)))
    return lo, max(hi, lo + 1)


class Panel:
    """One log-log panel at (x0, y0) of the drawing."""

    def __init__(self, x0, y0, title, y_label, xs, ys):
        self.x0, self.y0, self.title, self.y_label = x0, y0, title, y_label
        self.xd, self.yd = decades(xs), decades(ys)

    def px(self, x):
        lo, hi = self.xd
        return self.x0 + MARGIN_L + (math.log10(x) - lo) / (hi - lo) * (PANEL_W - MARGIN_L - MARGIN_R)

    def py(self, y):
        lo, hi = self.yd
        return self.y0 + PANEL_H - MARGIN_B - (math.log10(y) - lo) / (hi - lo) * (PANEL_H - MARGIN_T - MARGIN_B)

    def frame(self):
        out = [f'<text x="{self.x0 + PANEL_W / 2}" y="{self.y0 + 22}" text-anchor="middle" font-weight="bold">'
               f'{escape(self.title)}</text>']
        left, right = self.x0 + MARGIN_L, self.x0 + PANEL_W - MARGIN_R
        top, bottom = self.y0 + MARGIN_T, self.y0 + PANEL_H - MARGIN_B
        out.append(f'<rect x="{left}" y="{top}" width="{right - left}" height="{bottom - top}" fill="none" stroke="#888"/>')
        for e in range(self.xd[0], self.xd[1] + 1):
            x = self.px(10.0 ** e)
            out.append(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{bottom}" stroke="#ddd"/>')
            out.append(f'<text x="{x:.1f}" y="{bottom + 16}" text-anchor="middle">{10.0 ** e:g}</text>')
        for e in range(self.yd[0], self.yd[1] + 1):
            y = self.py(10.0 ** e)
            out.append(f'<line x1="{left}" y1="{y:.1f}" x2="{right}" y2="{y:.1f}" stroke="#ddd"/>')
            out.append(f'<text x="{left - 6}" y="{y + 4:.1f}" text-anchor="end">{10.0 ** e:g}</text>')
        out.append(f'<text x="{(left + right) / 2}" y="{bottom + 36}" text-anchor="middle">area (km²)</text>')
        out.append(f'<text transform="translate({self.x0 + 16},{(top + bottom) / 2}) rotate(-90)" '
                   f'text-anchor="middle">{escape(self.y_label)}</text>')
        return out

    def line(self, points, colour, dashed, label):
        pts = " ".join(f"{self.px(x):.1f},{self.py(y):.1f}" for x, y in points)
        dash = ' stroke-dasharray="6,4"' if dashed else ""
        out = [f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="1.8"{dash}>'
               f'<title>{escape(label)}</title></polyline>']
        out += [f'<circle cx="{self.px(x):.1f}" cy="{self.py(y):.1f}" r="3" fill="{colour}"/>' for x, y in points]
        return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("csv", nargs="?", default="docs/cost-curve.csv")
    parser.add_argument("-o", "--output", default="docs/cost-curve.svg")
    args = parser.parse_args()
    rows = read_rows(args.csv)

    # One series per (machine, backend): solid lines for the first, dashed for the others.
    groups = {}
    for r in rows:
        groups.setdefault((r["machine"], r["backend"]), []).append(r)
    for g in groups.values():
        g.sort(key=lambda r: float(r["area_km2"]))

    times = [(s, g, [(number(r["area_km2"]), number(r.get(f"{s}_s"))) for r in rows_])
             for s in STAGES for g, rows_ in groups.items()]
    memory = [(m, g, [(number(r["area_km2"]), number(r.get(m))) for r in rows_])
              for m in ("peak_host_gib", "peak_device_gib") for g, rows_ in groups.items()]
    times = [(s, g, [p for p in pts if p[0] and p[1]]) for s, g, pts in times]
    memory = [(m, g, [p for p in pts if p[0] and p[1]]) for m, g, pts in memory]
    times = [t for t in times if t[2]]
    memory = [m for m in memory if m[2]]
    if not times:
        sys.exit(f"plot-cost-curve: {args.csv} has no positive stage times")
    xs = [x for _, _, pts in times + memory for x, _ in pts]

    time_panel = Panel(0, 0, "Time per stage", "seconds", xs, [y for _, _, pts in times for _, y in pts])
    svg = time_panel.frame()
    group_names = list(groups)
    for stage, group, pts in times:
        svg += time_panel.line(pts, COLOURS[STAGES.index(stage)], group_names.index(group) > 0,
                               f"{stage}, {group[1]} on {group[0]}")
    if memory:
        mem_panel = Panel(PANEL_W, 0, "Peak memory", "GiB", xs, [y for _, _, pts in memory for _, y in pts])
        svg += mem_panel.frame()
        for kind, group, pts in memory:
            colour = "#000000" if kind == "peak_host_gib" else "#d62728"
            svg += mem_panel.line(pts, colour, group_names.index(group) > 0,
                                  f"{kind.replace('peak_', '').replace('_gib', '')}, {group[1]} on {group[0]}")

    # Legend: stage colours, then the line style of each (machine, backend).
    legend_y = PANEL_H + 10
    for i, stage in enumerate(STAGES):
        x = 20 + i * 125
        svg.append(f'<line x1="{x}" y1="{legend_y}" x2="{x + 22}" y2="{legend_y}" stroke="{COLOURS[i]}" stroke-width="2"/>')
        svg.append(f'<text x="{x + 27}" y="{legend_y + 4}">{escape(stage)}</text>')
    for i, (machine, backend) in enumerate(group_names):
        y = legend_y + 20 * (i + 1)
        dash = ' stroke-dasharray="6,4"' if i > 0 else ""
        svg.append(f'<line x1="20" y1="{y}" x2="42" y2="{y}" stroke="#000" stroke-width="2"{dash}/>')
        svg.append(f'<text x="47" y="{y + 4}">{escape(backend)} backend on {escape(machine)}</text>')
    if memory:
        svg.append(f'<text x="{PANEL_W + 20}" y="{legend_y + 24}">memory: black host, red device</text>')
    height = legend_y + 20 * (len(group_names) + 1) + 10
    width = 2 * PANEL_W if memory else PANEL_W
    doc = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="sans-serif" font-size="12">\n<rect width="100%" height="100%" fill="white"/>\n'
           + "\n".join(svg) + "\n</svg>\n")
    with open(args.output, "w") as f:
        f.write(doc)
    print(f"plot-cost-curve: wrote {args.output} ({len(rows)} rows, {len(groups)} series)")


if __name__ == "__main__":
    main()
