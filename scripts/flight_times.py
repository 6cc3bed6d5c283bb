#!/usr/bin/env python3
"""Per-flight figures of a plan's trajectory.json, computed independently of reconplan: estimate,
time under the climb/descent model (5 m/s horizontal, 3 up, 2 down, 60 deg/s yaw and gimbal) plus
the holds, metres climbed, the deepest dive on the transits (a descent followed by a climb), pitch range.
Usage: python3 scripts/flight_times.py OUT_DIR/trajectory.json"""
import json, math, sys
t = json.load(open(sys.argv[1]))
H, UP, DN, YAW, GIM = 5.0, 3.0, 2.0, 60.0, 60.0
print(f"flights {len(t['flights'])}, images {t['images']}, distance {t['distance_m']:.0f} m, estimate {t['duration_s']:.0f} s")
for k, f in enumerate(t['flights']):
    s = f['samples']
    motion = 0.0
    for a, b in zip(s, s[1:]):
        dx, dy, dz = b[0]-a[0], b[1]-a[1], b[2]-a[2]
        turn = abs((b[3]-a[3]+180) % 360 - 180); tilt = abs(b[4]-a[4])
        motion += max(math.hypot(dx, dy)/H, dz/UP if dz > 0 else -dz/DN, turn/YAW, tilt/GIM)
    holds = sum(w.get('hold_s', 0.0) for w in f['waypoints'] if w['kind'] == 'view')
    views = [i for i, r in enumerate(s) if r[6] >= 0]
    def dive(seg):
        # the deepest descent that is followed by a climb again (a dive), in metres
        worst, peak = 0.0, seg[0][2]
        lowest = None
        for r in seg:
            z = r[2]
            if lowest is None or z < lowest: lowest = z
            if z > lowest + 1e-6 and peak > lowest + 1e-6: worst = max(worst, min(peak, z) - lowest)
            if z >= peak: peak, lowest = z, z
        return worst
    out, back = s[:views[0]+1], s[views[-1]:]
    climb = sum(max(0, b[2]-a[2]) for a, b in zip(s, s[1:]))
    print(f"  flight {k+1}: {len(f['views'])} views, estimate {f['duration_s']:.0f} s, "
          f"motion at 5/3/2 m/s {motion:.0f} s + holds {holds:.0f} s, climbed {climb:.0f} m, "
          f"dive out {dive(out):.1f} m back {dive(back):.1f} m, min height on the way back {min(r[2] for r in back):.1f} m, "
          f"pitch [{min(r[4] for r in s):.1f}, {max(r[4] for r in s):.1f}]")
