#!/usr/bin/env python3
"""Interrupting `reconplan plan` (issue 20): a SIGINT while a stage runs leaves no output directory
but <out>.partial with summary.json "status": "interrupted", exit 130; a rerun completes and
removes the partial one; a SIGTERM during a later rerun exits 143 and leaves the earlier complete
output unchanged; a second signal ends the run at once; a concurrent run into the same directory
is refused; a SIGINT inside a long stage (an initial network whose evaluation would take a minute)
ends the run within seconds, not at the stage's end; a finished run leaves no lock file. Uses a
small, fast plan. Usage: interrupt.py RECONPLAN"""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

FAST = ["--set", "sampling.density_per_m2=2", "--set", "initial_views.altitude_m=40",
        "--set", "optimizer.max_time_s=0", "--set", "optimizer.max_iterations=400000"]


def start(reconplan, out, *extra):
    return subprocess.Popen([reconplan, "plan", "-o", out, *FAST, *extra], stderr=subprocess.PIPE,
                            stdout=subprocess.DEVNULL, text=True)


def wait_for(proc, text, timeout=120):
    """Reads stderr until `text` appears; returns what was read."""
    seen, deadline = "", time.time() + timeout
    while time.time() < deadline:
        line = proc.stderr.readline()
        if not line:
            break
        seen += line
        if text in line:
            return seen
    raise AssertionError(f"'{text}' never appeared:\n{seen}")


def check(condition, message):
    if not condition:
        raise AssertionError(message)


def main():
    reconplan = os.path.abspath(sys.argv[1])
    d = tempfile.mkdtemp(prefix="reconplan-interrupt-")
    out = os.path.join(d, "plan")
    try:
        # 1. SIGINT during the optimizer: no output directory, a partial one beside it, exit 130.
        p = start(reconplan, out)
        wait_for(p, "stage optimize: started")
        time.sleep(0.5)
        p.send_signal(signal.SIGINT)
        err = p.stderr.read()
        rc = p.wait(60)
        check(rc == 130, f"SIGINT: exit {rc}, expected 130\n{err}")
        check(not os.path.exists(out), "SIGINT: the output directory exists, as if complete")
        summary = json.load(open(os.path.join(out + ".partial", "summary.json")))
        check(summary["status"] == "interrupted" and summary["partial"] is True, f"partial summary: {summary}")
        check(os.path.exists(os.path.join(out + ".partial", "views.csv")), "the optimized views so far are not kept")
        check("stage tour" not in err or "skipped" in err, "the tour ran after the interruption")
        check(".partial" in err, f"the message does not say where the partial outputs are:\n{err}")

        # 2. A concurrent run into the same directory is refused while a run holds it.
        p = start(reconplan, out)
        wait_for(p, "stage proxy: started")
        q = subprocess.run([reconplan, "plan", "-o", out, *FAST], capture_output=True, text=True, timeout=60)
        check(q.returncode == 2 and "in use by another reconplan run" in q.stderr, f"concurrent run: {q.stderr}")
        # 3. ... and that first run completes: the rerun succeeds and clears the partial output.
        p.stderr.read()
        rc = p.wait(300)
        check(rc == 0, f"rerun: exit {rc}")
        summary = json.load(open(os.path.join(out, "summary.json")))
        check(summary["status"] == "complete", f"rerun summary: {summary['status']}")
        check(not os.path.exists(out + ".partial"), "the partial output of the interrupted run survived")
        check(summary["outputs"]["views"] == os.path.join(out, "views.csv"),
              f"summary names the staging directory: {summary['outputs']['views']}")
        check(not os.path.exists(os.path.join(d, ".plan.lock")), "the finished run left its lock file")
        before = open(os.path.join(out, "summary.json")).read()

        # 4. SIGTERM during a rerun: exit 143, the earlier complete output unchanged.
        p = start(reconplan, out, "--set", "seed=2")
        wait_for(p, "stage engine: started")
        p.send_signal(signal.SIGTERM)
        p.stderr.read()
        rc = p.wait(60)
        check(rc == 143, f"SIGTERM: exit {rc}, expected 143")
        check(open(os.path.join(out, "summary.json")).read() == before, "SIGTERM damaged the earlier output")

        # 5. A second SIGINT ends the run at once.
        p = start(reconplan, out)
        wait_for(p, "stage optimize: started")
        p.send_signal(signal.SIGINT)
        time.sleep(0.05)
        t0 = time.time()
        p.send_signal(signal.SIGINT)
        rc = p.wait(10)
        check(rc == 130 and time.time() - t0 < 5, f"second SIGINT: exit {rc} after {time.time() - t0:.1f} s")
        check(open(os.path.join(out, "summary.json")).read() == before, "the second SIGINT damaged the earlier output")
        # 6. SIGINT inside a long stage: the evaluation of a dense initial network (quadratic in
        #    the views per sample: about a minute here) stops within seconds, not at its end.
        long_out = os.path.join(d, "long")
        p = start(reconplan, long_out, "--set", "initial_views.pattern=uniform", "--set", "initial_views.count=20000",
                  "--set", "optimizer=none")
        wait_for(p, "stage initial_views: started")
        time.sleep(1.0)
        t0 = time.time()
        p.send_signal(signal.SIGINT)
        err = p.stderr.read()
        rc = p.wait(60)
        took = time.time() - t0
        check(rc == 130, f"SIGINT in initial_views: exit {rc}, expected 130\n{err}")
        check("stage initial_views: done" not in err, f"the stage ran to its end before stopping:\n{err}")
        check(took < 5, f"SIGINT in initial_views: {took:.1f} s to stop")
        check("during the initial_views stage" in err, f"the message does not name the stage:\n{err}")
        partial = long_out + ".partial"
        check(json.load(open(os.path.join(partial, "summary.json")))["status"] == "interrupted", "no partial summary")
        check(os.path.exists(os.path.join(partial, "initial_views.csv")), "the initial network is not kept")
        check(not os.path.exists(long_out) and not os.path.exists(os.path.join(d, ".long.lock")),
              "the interrupted run left an output directory or its lock file")
        print(f"interrupt: all checks passed (a SIGINT inside initial_views stopped in {took:.2f} s)")
        return 0
    except AssertionError as e:
        print(f"FAIL {e}")
        return 1
    finally:
        shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
