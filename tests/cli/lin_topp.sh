#!/bin/bash
# pickplace traj lin re-timed time-optimally (issue 13): the 100 mm vertical line of seed6r
# (TCP x 170 mm, tool down, z 55 -> -45 mm) at 6250 mm/s is limited by the joints; a higher
# TCP acceleration never makes it slower, and at 1e6 m/s^2 it takes the joints' time-optimal
# 0.5616 s (TOPP-RA, 1000 grid points) within 0.1 %, shorter than at the default 1 m/s^2.
set -euo pipefail
P=${PICKPLACE:?set PICKPLACE to the pickplace binary}
fail() { echo "FAIL: $*" >&2; exit 1; }

duration() {  # the summary's "duration 0.561636 s" at TCP acceleration $1 [mm/s^2]
  "$P" traj lin --mm --deg --from-pose 170,0,55,180,0,0 --to-pose 170,0,-45,180,0,0 \
    --speed 6250 --acceleration "$1" 2>/dev/null | sed -n 's/.*duration \([0-9.]*\) s.*/\1/p'
}
slow=$(duration 1000)
mid=$(duration 2000)
fast=$(duration 1e9)
[ -n "$slow" ] && [ -n "$mid" ] && [ -n "$fast" ] || fail "no duration in the summary"
python3 - "$slow" "$mid" "$fast" <<'PY' || fail "durations $slow, $mid, $fast s"
import sys
slow, mid, fast = map(float, sys.argv[1:])
assert fast <= mid <= slow, (slow, mid, fast)
assert fast < slow * 0.95, (slow, fast)
assert abs(fast - 0.5616) <= 1e-3 * 0.5616, fast
PY
# The re-timed line stays within the joint limits at every 1 ms sample (seed6r: 120 deg/s and
# 360 deg/s^2 for joints 1-3, 180 and 720 for joints 4-6); joints 2 and 3 are at their
# acceleration limits (the line is bang-bang in the joints' accelerations).
"$P" traj lin --mm --deg --from-pose 170,0,55,180,0,0 --to-pose 170,0,-45,180,0,0 --speed 6250 \
  --acceleration 1e9 --dt 0.001 --csv - 2>/dev/null | python3 -c '
import csv, math, sys
rows = list(csv.DictReader(sys.stdin))
v_lim = [math.radians(v) for v in (120, 120, 120, 180, 180, 180)]
a_lim = [math.radians(a) for a in (360, 360, 360, 720, 720, 720)]
v = max(abs(float(r[f"qd{i + 1}"])) / v_lim[i] for r in rows for i in range(6))
a = max(abs(float(r[f"qdd{i + 1}"])) / a_lim[i] for r in rows for i in range(6))
assert v <= 1 + 1e-6 and 0.99 < a <= 1 + 1e-6, (v, a)
assert abs(float(rows[-1]["tcp_z"]) + 0.045) < 1e-9, rows[-1]["tcp_z"]
for r in rows:
    assert abs(float(r["tcp_x"]) - 0.17) < 1e-6, r["t"]
' || fail "the 1 ms samples of the fast line"
echo "lin_topp: all good ($slow s at 1 m/s^2, $fast s at 1e6 m/s^2)"
