#!/usr/bin/env python3
"""Screenshots of a report.html for the docs (docs/report.md), in headless chromium.

usage: screenshot_report.py REPORT.html OUT.png [--map] [--click-view]
  --map         open the map view (report.html#map; georeferenced plans)
  --click-view  click the camera nearest the canvas centre first (shows its pose and samples)
"""
import argparse
import base64
import math
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report_browser_test import Browser, Page  # noqa: E402


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("report")
    parser.add_argument("out")
    parser.add_argument("--map", action="store_true")
    parser.add_argument("--click-view", action="store_true")
    args = parser.parse_args()
    width, height = 1400, 900
    browser = Browser(shutil.which("chromium"), width, height)
    try:
        page = Page(browser, width, height)
        page.send("Page.navigate", {"url": "file://" + os.path.abspath(args.report) + ("#map" if args.map else "")})
        while not page.evaluate("!!(window.reconplanReport && (reconplanReport.ready || reconplanReport.errors.length))"):
            time.sleep(0.1)
        if args.click_view:
            rect = page.evaluate("reconplanReport.canvasRect()")
            n = page.evaluate("reconplanReport.meta.views.count")
            positions = page.evaluate("Array.from({length: %d}, (_, v) => reconplanReport.viewScreenPosition(v))" % n)
            cx, cy = rect["x"] + rect["width"] / 2, rect["y"] + rect["height"] / 2
            p = min((p for p in positions if p), key=lambda p: math.hypot(p["x"] - cx, p["y"] - cy))
            page.click(p["x"], p["y"])
        page.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => r(1))))")
        shot = page.send("Page.captureScreenshot", {"format": "png"})
        with open(args.out, "wb") as f:
            f.write(base64.b64decode(shot["data"]))
        errors = page.collect_errors()
        if errors:
            print("page errors:", errors)
            return 1
    finally:
        browser.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
