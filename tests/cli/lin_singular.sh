#!/bin/bash
# pickplace traj lin through the wrist singularity (issue 13): a line the joints follow
# continuously is planned, the flip said where; a line that needs a jump or unbounded joint
# speed fails, saying where.
set -euo pipefail
P=${PICKPLACE:?set PICKPLACE to the pickplace binary}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# seed6r, TCP x 170 mm, tool down, z 50 -> -50 mm: the wrist straightens (joint 5 through
# -90 deg, joints 4 and 6 at 0) at 98.197 mm. Planned, and re-timed by the joint limits.
"$P" traj lin --mm --deg --from-pose 170,0,50,180,0,0 --to-pose 170,0,-50,180,0,0 --dt 0.001 \
  --csv "$tmp/lin.csv" >"$tmp/out.txt" 2>"$tmp/err.txt" ||
  fail "the line through the wrist singularity: $(cat "$tmp/err.txt")"
grep -q "lin passes through the wrist singularity at 98.19[0-9] mm along the line" "$tmp/err.txt" ||
  fail "no flip warning: $(cat "$tmp/err.txt")"
"$P" traj lin --mm --deg --from-pose 170,0,50,180,0,0 --to-pose 170,0,-50,180,0,0 2>/dev/null |
  grep -q "branch front/up/noflip to front/up/flip" || fail "the summary names both branches"
python3 - "$tmp/lin.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert abs(float(rows[0]["tcp_z"]) - 0.05) < 1e-9 and abs(float(rows[-1]["tcp_z"]) + 0.05) < 1e-9
for r in rows:  # on the vertical line x = 0.17, y = 0
    assert abs(float(r["tcp_x"]) - 0.17) < 1e-6 and abs(float(r["tcp_y"])) < 1e-6, r
# The joints move continuously: no jump between 1 ms samples (a wrist flip would be pi).
for a, b in zip(rows, rows[1:]):
    step = max(abs(float(b[f"q{i}"]) - float(a[f"q{i}"])) for i in range(1, 7))
    assert step < 0.01, (a["t"], step)
# Within the joint velocity limits of seed6r (its slowest joint: 2.62 rad/s at most).
for r in rows:
    assert max(abs(float(r[f"qd{i}"])) for i in range(1, 7)) < 2.62 * 1.001, r["t"]
PY

# The same line ending 0.0005 deg of roll off the tool-down orientation misses the singular pose
# by a hair: joints 4 and 6 would swing half a turn while the TCP moves 27 um, slower than 1e-4
# of its speed. Exit 1, saying where. (At 0.001 deg off the swing takes 54 um of the line:
# since the re-timing on the path grid (issue 13) the joints follow it at their limits, the
# TCP at 2.2e-4 of its speed, and the line is planned, 1.89 s.)
set +e
"$P" traj lin --mm --deg --from-pose 170,0,50,180,0,0 --to-pose 170,0,-50,180.0005,0,0 \
  >/dev/null 2>"$tmp/err.txt"
code=$?
set -e
[ $code -eq 1 ] || fail "a line that misses the singular pose by a hair should exit 1, got $code"
grep -q "lin fails at 98\.[0-9]* mm of 100.000 mm along the line" "$tmp/err.txt" ||
  fail "no location: $(cat "$tmp/err.txt")"
grep -q "singularity" "$tmp/err.txt" || fail "no reason: $(cat "$tmp/err.txt")"
echo "lin_singular: all good"
