#!/usr/bin/env python3
"""The plan report in a real browser: plans the default config (optimizer time cut to a few
seconds), opens its report.html in Debian's headless chromium over the DevTools protocol
(--remote-debugging-pipe, so no WebSocket library is needed) and checks, from outside the page:
  - no console errors and no uncaught exceptions while it loads and while a view is clicked;
  - the 3D canvas is not blank (pixel statistics of a PNG screenshot, decoded here);
  - every figure the page shows next to a summary.json key equals that value (to the digits shown),
    and the flights table's heights equal those computed here from trajectory.json;
  - a real mouse click on a camera shows that view's id and pose as in views.json.
Exit code 77 (ctest: skipped) where chromium is missing.

usage: report_browser_test.py --reconplan BUILD/bin/reconplan --workdir DIR
"""
import argparse
import base64
import fcntl
import json
import math
import os
import queue
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import threading
import time
import zlib

SKIP = 77


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


# --- DevTools protocol over chromium's pipe (fd 3: commands in, fd 4: replies out, NUL-separated) ---
class Browser:
    def __init__(self, chromium, width, height):
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()

        def child_fds():
            # Move the pipe ends to fds 3 and 4 (via high numbers, so that no end is clobbered).
            a = fcntl.fcntl(to_browser_r, fcntl.F_DUPFD, 10)
            b = fcntl.fcntl(from_browser_w, fcntl.F_DUPFD, 10)
            os.dup2(a, 3)
            os.dup2(b, 4)
            os.set_inheritable(3, True)
            os.set_inheritable(4, True)

        self.profile = tempfile.mkdtemp(prefix="reconplan-chromium-")
        args = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--hide-scrollbars",
                "--window-size=%d,%d" % (width, height), "--user-data-dir=" + self.profile,
                "--remote-debugging-pipe", "about:blank"]
        self.process = subprocess.Popen(args, preexec_fn=child_fds, close_fds=False,
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._next_id = 0
        self._replies = {}
        self._lock = threading.Condition()
        self.events = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        pending = b""
        while True:
            chunk = os.read(self._from_browser, 1 << 20)
            if not chunk:
                with self._lock:
                    self._replies[None] = "closed"
                    self._lock.notify_all()
                return
            pending += chunk
            while b"\0" in pending:
                message, pending = pending.split(b"\0", 1)
                data = json.loads(message)
                if "id" in data:
                    with self._lock:
                        self._replies[data["id"]] = data
                        self._lock.notify_all()
                else:
                    self.events.put(data)

    def send(self, method, params=None, session=None, timeout=60):
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self._to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.time() + timeout
        with self._lock:
            while self._next_id not in self._replies:
                if None in self._replies:
                    fail("chromium closed the DevTools pipe during " + method)
                left = deadline - time.time()
                if left <= 0:
                    fail("no DevTools reply to %s within %d s" % (method, timeout))
                self._lock.wait(left)
            reply = self._replies.pop(self._next_id)
        if "error" in reply:
            fail("DevTools %s: %s" % (method, reply["error"]))
        return reply.get("result", {})

    def close(self):
        try:
            self.send("Browser.close", timeout=10)
        except SystemExit:
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
        shutil.rmtree(self.profile, ignore_errors=True)


class Page:
    def __init__(self, browser, width, height):
        self.browser = browser
        target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Runtime", "Log", "Page"):
            self.send(domain + ".enable")
        self.send("Emulation.setDeviceMetricsOverride",
                  {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})
        self.errors = []

    def send(self, method, params=None, timeout=60):
        return self.browser.send(method, params, self.session, timeout)

    def evaluate(self, expression):
        result = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True, "awaitPromise": True})
        if "exceptionDetails" in result:
            fail("evaluating %s: %s" % (expression, result["exceptionDetails"]))
        return result["result"].get("value")

    def collect_errors(self):
        """Console errors, uncaught exceptions and error log entries seen so far."""
        while True:
            try:
                event = self.browser.events.get_nowait()
            except queue.Empty:
                return self.errors
            method, params = event.get("method"), event.get("params", {})
            if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
                self.errors.append("console.%s: %s" % (params["type"], " ".join(
                    str(a.get("value", a.get("description", ""))) for a in params.get("args", []))))
            elif method == "Runtime.exceptionThrown":
                details = params.get("exceptionDetails", {})
                self.errors.append("exception: " + str(details.get("exception", {}).get("description", details.get("text"))))
            elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
                self.errors.append("log: " + params["entry"].get("text", ""))

    def click(self, x, y):
        for kind in ("mouseMoved", "mousePressed", "mouseReleased"):
            params = {"type": kind, "x": x, "y": y}
            if kind != "mouseMoved":
                params.update({"button": "left", "clickCount": 1, "buttons": 1 if kind == "mousePressed" else 0})
            self.send("Input.dispatchMouseEvent", params)


# --- PNG decoding (8-bit RGB/RGBA, non-interlaced: what chromium writes) ------------------------------
def decode_png(data):
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail("screenshot is not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, color_type, _, _, interlace = header
    if depth != 8 or color_type not in (2, 6) or interlace:
        fail("unexpected PNG format (depth %d, colour type %d)" % (depth, color_type))
    channels = 3 if color_type == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        previous = line
    return width, height, channels, rows


def canvas_statistics(png, background):
    width, height, channels, rows = decode_png(png)
    differing, colours, total = 0, set(), 0
    for row in rows[::2]:
        for x in range(0, width, 2):
            r, g, b = row[x * channels:x * channels + 3]
            total += 1
            if max(abs(r - background[0]), abs(g - background[1]), abs(b - background[2])) > 16:
                differing += 1
            colours.add((r >> 3, g >> 3, b >> 3))
    return differing / total, len(colours)


# --- checks -----------------------------------------------------------------------------------------
def json_pointer(document, path):
    node = document
    for part in path.split("/")[1:]:
        node = node[int(part)] if isinstance(node, list) else node[part]
    return node


def shown_number(text):
    match = re.search(r"-?\d+(\.\d+)?", text.replace("\u2212", "-"))
    if not match:
        return None, 0
    decimals = len(match.group(1)) - 1 if match.group(1) else 0
    return float(match.group(0)), decimals


def check_figures(cells, summary):
    checked = set()
    for key, text, unit in cells:
        value = json_pointer(summary, key)
        if isinstance(value, list):
            value = len(value)
        number, decimals = shown_number(text)
        if number is None:
            fail("figure %s shows %r, not a number" % (key, text))
        tolerance = 0.5 * 10 ** (-decimals)  # half a unit of the last digit shown
        if re.fullmatch(r"-?\d+(\.\d+)?e[+-]\d+", text.strip()):
            number = float(text)
        if key.endswith("/objective"):
            tolerance = max(tolerance, 5e-6 * abs(value))  # six significant digits
        if text.strip().endswith("%"):
            number, tolerance = number / 100.0, tolerance / 100.0
        if unit == "min":
            number, tolerance = number * 60.0, tolerance * 60.0
        tolerance = tolerance * 1.0001 + 1e-12
        if abs(number - value) > tolerance:
            fail("figure %s: the page shows %r, summary.json has %r" % (key, text, value))
        checked.add(key)
    for required in ("/results/initial_views/figures/objective", "/results/optimize/figures/objective",
                     "/results/optimize/figures/mean_h", "/results/optimize/figures/fraction_unseen",
                     "/results/initial_views/figures/num_samples", "/results/trajectory/distance_m",
                     "/results/trajectory/flights/0/duration_s", "/stages/optimize", "/total_seconds"):
        if required not in checked:
            fail("the page does not show summary.json's " + required)
    return len(checked)


def check_flight_heights(heights, trajectory):
    flights = trajectory["flights"]
    if len(heights) != len(flights):
        fail("flights table has %d rows, trajectory.json %d flights" % (len(heights), len(flights)))
    for text, flight in zip(heights, flights):
        z = [row[2] for row in flight["samples"]]
        expected = max(z) - z[0]
        if abs(float(text) - expected) > 0.051:
            fail("max height above take-off: page %s m, trajectory.json %.3f m" % (text, expected))


def samples_in_frustum(ply_path, view, hfov_deg, vfov_deg, max_distance, max_angle_deg):
    """Samples of samples.ply in the view's frustum, within d_max and facing it (no occlusion test):
    an upper bound of what the page may call seen, computed from the files alone."""
    data = open(ply_path, "rb").read()
    header_end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:header_end].decode()
    if "property float nx" not in header or "property float reconstructability" not in header:
        fail("samples.ply has an unexpected layout:\n" + header)
    count = int(header.split("element vertex ")[1].split("\n")[0])
    record = struct.Struct("<6f3Bf")
    yaw, pitch = math.radians(view["yaw_deg"]), math.radians(view["pitch_deg"])
    f = (math.cos(pitch) * math.sin(yaw), math.cos(pitch) * math.cos(yaw), math.sin(pitch))
    r = (math.cos(yaw), -math.sin(yaw), 0.0)
    d = (f[1] * r[2] - f[2] * r[1], f[2] * r[0] - f[0] * r[2], f[0] * r[1] - f[1] * r[0])
    tx, ty = math.tan(math.radians(hfov_deg / 2)), math.tan(math.radians(vfov_deg / 2))
    cos_max = math.cos(math.radians(max_angle_deg))
    inside = 0
    for x, y, z, nx, ny, nz, _, _, _, _ in record.iter_unpack(data[header_end:header_end + count * record.size]):
        q = (x - view["x"], y - view["y"], z - view["z"])
        distance = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2])
        depth = q[0] * f[0] + q[1] * f[1] + q[2] * f[2]
        if distance > max_distance or depth <= 0:
            continue
        if abs((q[0] * r[0] + q[1] * r[1]) / depth) > tx or abs((q[0] * d[0] + q[1] * d[1] + q[2] * d[2]) / depth) > ty:
            continue
        if -(nx * q[0] + ny * q[1] + nz * q[2]) / distance >= cos_max:
            inside += 1
    return inside


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--reconplan", required=True)
    parser.add_argument("--workdir", required=True)
    args = parser.parse_args()
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("SKIP: chromium not found; install it with scripts/install-deps.sh (Debian package chromium)")
        return SKIP

    shutil.rmtree(args.workdir, ignore_errors=True)
    out = os.path.join(args.workdir, "plan")
    # The default plan, with the optimizer's time cut so that the test takes seconds.
    run = subprocess.run([args.reconplan, "plan", "-q", "-o", out, "--set", "optimizer.max_time_s=3"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if run.returncode != 0:
        fail("reconplan plan failed:\n" + run.stdout)
    report = os.path.join(out, "report.html")
    if not os.path.isfile(report):
        fail("reconplan plan wrote no report.html:\n" + run.stdout)
    if "open the report in a browser: " + os.path.abspath(report) not in run.stdout:
        fail("reconplan plan does not print the report's path:\n" + run.stdout)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "views.json")) as f:
        views = json.load(f)["views"]
    with open(os.path.join(out, "trajectory.json")) as f:
        trajectory = json.load(f)

    width, height = 1400, 900
    browser = Browser(chromium, width, height)
    try:
        page = Page(browser, width, height)
        page.send("Page.navigate", {"url": "file://" + os.path.abspath(report)})
        deadline = time.time() + 60
        while not page.evaluate("!!(window.reconplanReport && (window.reconplanReport.ready || window.reconplanReport.errors.length))"):
            if time.time() > deadline:
                fail("the report did not become ready within 60 s")
            time.sleep(0.2)
        errors = page.collect_errors()
        if errors:
            fail("errors while loading the report:\n  " + "\n  ".join(errors))

        cells = page.evaluate("Array.from(document.querySelectorAll('[data-key]')).map(e => [e.dataset.key, e.textContent, e.dataset.unit || ''])")
        figures = check_figures(cells, summary)
        check_flight_heights(page.evaluate("Array.from(document.querySelectorAll('[data-trajectory=max_height_above_takeoff_m]')).map(e => e.textContent)"), trajectory)

        rect = page.evaluate("reconplanReport.canvasRect()")
        shot = page.send("Page.captureScreenshot", {"format": "png", "clip": {
            "x": rect["x"], "y": rect["y"], "width": rect["width"], "height": rect["height"], "scale": 1}})
        png = base64.b64decode(shot["data"])
        differing, colours = canvas_statistics(png, (0xf4, 0xf5, 0xf7))
        if differing < 0.10 or colours < 40:
            fail("the 3D canvas looks blank: %.1f %% of pixels differ from the background, %d colours" % (100 * differing, colours))

        # Click the camera nearest the canvas centre that no other camera crowds on screen.
        positions = page.evaluate("Array.from({length: %d}, (_, v) => reconplanReport.viewScreenPosition(v))" % len(views))
        inside = [(v, p) for v, p in enumerate(positions) if p and rect["x"] + 20 < p["x"] < rect["x"] + rect["width"] - 20
                  and rect["y"] + 20 < p["y"] < rect["y"] + rect["height"] - 20]
        if not inside:
            fail("no camera is in the canvas after loading")
        centre = (rect["x"] + rect["width"] / 2, rect["y"] + rect["height"] / 2)
        lonely = [(v, p) for v, p in inside if all(math.hypot(p["x"] - q["x"], p["y"] - q["y"]) > 14 for u, q in inside if u != v)]
        candidates = lonely or inside
        view, position = min(candidates, key=lambda vp: math.hypot(vp[1]["x"] - centre[0], vp[1]["y"] - centre[1]))
        page.click(position["x"], position["y"])
        shown = page.evaluate("['view-id','view-x','view-y','view-z','view-yaw','view-pitch','view-samples'].map(id => "
                              "(document.getElementById(id) || {}).textContent || null)")
        if shown[0] is None:
            fail("clicking camera %d at (%.0f, %.0f) showed no view" % (view, position["x"], position["y"]))
        picked = int(shown[0])
        if picked != view and lonely:
            fail("clicked camera %d, the page shows view %d" % (view, picked))
        expected = views[picked]
        for text, key, tolerance in zip(shown[1:6], ("x", "y", "z", "yaw_deg", "pitch_deg"), (2e-3, 2e-3, 2e-3, 0.011, 0.011)):
            if abs(float(text) - expected[key]) > tolerance:
                fail("view %d: the page shows %s = %s, views.json has %r" % (picked, key, text, expected[key]))
        # Its samples: some, and (every sample is shown in the default plan) no more than lie in its
        # frustum by this test's own count (2 % slack for the depth map's pixel edges).
        seen = int(shown[6])
        camera = page.evaluate("reconplanReport.meta.camera")
        if page.evaluate("reconplanReport.meta.samples.display_count") != summary["results"]["optimize"]["figures"]["num_samples"]:
            fail("the default plan's samples should all be shown")
        bound = samples_in_frustum(os.path.join(out, "samples.ply"), expected, camera["horizontal_fov_deg"], camera["vertical_fov_deg"],
                                   summary["results"]["engine"]["max_distance_m"], camera["max_observation_angle_deg"])
        if not 0 < seen <= 1.02 * bound + 10:
            fail("view %d: the page shows %d samples seen, %d lie in its frustum facing it" % (picked, seen, bound))
        errors = page.collect_errors()
        if errors:
            fail("errors after clicking a view:\n  " + "\n  ".join(errors))
        print("PASS: %d figures equal summary.json; canvas %.0f %% drawn, %d colours; view %d's pose shown "
              "(%d samples seen, %d in its frustum)" % (figures, 100 * differing, colours, picked, seen, bound))
        return 0
    finally:
        browser.close()


if __name__ == "__main__":
    sys.exit(main())
