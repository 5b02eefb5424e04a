#!/bin/bash
# pickplace traj ptp|lin: the command-line contract (flags, CSV columns, exit codes, warnings).
set -euo pipefail
P=${PICKPLACE:?set PICKPLACE to the pickplace binary}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

header='t,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,qdd1,qdd2,qdd3,qdd4,qdd5,qdd6'

# PTP, minimum time, CSV on stdout: header, both ends, the end reached exactly.
for profile in cubic quintic lspb scurve; do
  "$P" traj ptp --from 0,0,0,0,0,0 --to 1,-0.5,0.5,0.66,-0.9,1.5 --profile $profile \
    --dt 0.01 --csv - >"$tmp/ptp.csv"
  head -1 "$tmp/ptp.csv" | grep -q "^$header" || fail "$profile: CSV header"
  first=$(sed -n 2p "$tmp/ptp.csv" | cut -d, -f1-7)
  [ "$first" = "0,0,0,0,0,0,0" ] || fail "$profile: first row $first"
  last=$(tail -1 "$tmp/ptp.csv" | cut -d, -f2-7)
  [ "$last" = "1,-0.5,0.5,0.66,-0.9,1.5" ] || fail "$profile: last row $last"
done

# A fixed duration with a remainder: the last sample falls at the end.
# (--dt lies in the one range of sample times, [0.0001, 0.1] s: docs/cli.md.)
"$P" traj ptp --from 0,0,0,0,0,0 --to 0.1,0,0,0,0,0 --profile lspb --duration 0.25 --dt 0.1 \
  --csv "$tmp/a.csv"
[ "$(wc -l <"$tmp/a.csv")" -eq 5 ] || fail "4 samples + header expected"
[ "$(tail -1 "$tmp/a.csv" | cut -d, -f1)" = "0.25" ] || fail "last sample at t = 0.25"

# Degrees, JSON.
"$P" traj ptp --deg --from 0,0,0,0,0,0 --to 90,0,0,0,0,0 --profile quintic --json "$tmp/p.json"
python3 - "$tmp/p.json" <<'PY'
import json, math, sys
j = json.load(open(sys.argv[1]))
assert abs(j["q"][-1][0] - math.pi / 2) < 1e-12, j["q"][-1]
assert j["units"]["q"] == "rad" and j["count"] == len(j["t"])
PY

# Too short a duration: honoured, warning on stderr naming the joint, exit 0.
"$P" traj ptp --from 0,0,0,0,0,0 --to 1,-0.5,0.5,0.66,-0.9,1.5 --profile quintic \
  --duration 0.3 >"$tmp/out.txt" 2>"$tmp/err.txt"
grep -q "warning: joint 6 (j6): velocity" "$tmp/err.txt" || fail "no joint 6 velocity warning"
grep -q "duration 0.300000 s" "$tmp/out.txt" || fail "duration not honoured"

# Boundary velocities (cubic) and the speed fraction.
"$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile cubic --from-velocity 0.5,0,0,0,0,0 \
  --to-velocity 0.2,0,0,0,0,0 --csv - | sed -n 2p | cut -d, -f8 | grep -qx "0.5" ||
  fail "start velocity"
t_full=$("$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile scurve --csv - | tail -1 | cut -d, -f1)
t_half=$("$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile scurve --speed 0.5 --csv - | tail -1 | cut -d, -f1)
python3 -c "import sys; a, b = $t_full, $t_half; sys.exit(0 if abs(b - 2 * a) < 1e-9 else 1)" ||
  fail "speed 0.5 should double the time ($t_full, $t_half)"

# Motion from any state: scurve (and quintic) with boundary velocities and accelerations. The
# first row carries the start state, the last the target state (exactly, for the scurve).
"$P" traj ptp --from 0,0,0,0,0,0 --to 1,-0.5,0.5,0.66,-0.9,1.5 --profile quintic \
  --from-velocity 0.5,0,0,0,0,-0.2 --to-velocity 0.3,-0.1,0,0,0.4,0 \
  --from-acceleration 1,0,0,-1,0,0 --to-acceleration 0,0,0.5,0,0,0 >/dev/null ||
  fail "quintic with boundary accelerations"
for profile in scurve; do
  "$P" traj ptp --from 0,0,0,0,0,0 --to 1,-0.5,0.5,0.66,-0.9,1.5 --profile $profile \
    --from-velocity 0.5,0,0,0,0,-0.2 --to-velocity 0.3,-0.1,0,0,0.4,0 \
    --from-acceleration 1,0,0,-1,0,0 --to-acceleration 0,0,0.5,0,0,0 --csv - >"$tmp/state.csv"
  sed -n 2p "$tmp/state.csv" | cut -d, -f8,13,14,17 | grep -qx "0.5,-0.2,1,-1" ||
    fail "$profile: start state $(sed -n 2p "$tmp/state.csv")"
  tail -1 "$tmp/state.csv" | cut -d, -f2,8,9,12,16 | grep -qx "1,0.3,-0.1,0.4,0.5" ||
    fail "$profile: target state $(tail -1 "$tmp/state.csv")"
done
"$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile scurve --from-velocity 1,0,0,0,0,0 |
  grep -q "minimum time, set by joint 1" || fail "scurve with a start velocity: summary"
# The issue's quintic: joint 1 from 2.9 to 3.0 rad at 1.5 rad/s peaks at 3.18 rad, over pi.
set +e
"$P" traj ptp --from 2.9,0,0,0,0,0 --to 3.0,0,0,0,0,0 --profile quintic \
  --from-velocity 1.5,0,0,0,0,0 >/dev/null 2>"$tmp/err.txt"
code=$?
set -e
[ $code -eq 1 ] || fail "a move over the joint limit should exit 1, got $code"
grep -q "joint 1 (j1): the quintic move peaks at 3.18" "$tmp/err.txt" ||
  fail "no joint and peak: $(cat "$tmp/err.txt")"
# Phase synchronisation (default) keeps the line and is never faster than --sync time.
t_phase=$("$P" traj ptp --from 0,0,0,0,0,0 --to 1,-0.5,0.5,0.66,-0.9,1.5 --profile lspb --csv - |
  tail -1 | cut -d, -f1)
t_time=$("$P" traj ptp --from 0,0,0,0,0,0 --to 1,-0.5,0.5,0.66,-0.9,1.5 --profile lspb \
  --sync time --csv - | tail -1 | cut -d, -f1)
python3 -c "import sys; sys.exit(0 if $t_phase >= $t_time else 1)" ||
  fail "phase ($t_phase s) shorter than time ($t_time s)"

# Bad input: exit 2 with a message.
expect_code() {
  local code=$1
  shift
  set +e
  "$@" >/dev/null 2>"$tmp/err.txt"
  local got=$?
  set -e
  [ $got -eq "$code" ] || fail "exit $got (expected $code): $* : $(cat "$tmp/err.txt")"
  [ -s "$tmp/err.txt" ] || fail "no message: $*"
}
expect_code 2 "$P" traj ptp --from 0,0,0 --to 1,0,0,0,0,0 --profile cubic
expect_code 2 "$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile linear
expect_code 2 "$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile lspb --duration 1 --blend 0.7
expect_code 2 "$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile lspb --from-velocity 1,0,0,0,0,0
expect_code 2 "$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile lspb --speed 0
expect_code 2 "$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile lspb --sync both
expect_code 2 "$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile cubic \
  --from-acceleration 1,0,0,0,0,0
expect_code 2 "$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile scurve \
  --from-acceleration 1,0,0,0,0
expect_code 1 "$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile scurve \
  --from-velocity 9,0,0,0,0,0
expect_code 2 "$P" traj ptp --from 0,0,0,0,0,0 --to 9,0,0,0,0,0 --profile lspb
expect_code 2 "$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile lspb --dt 0 --csv -
grep -q "blend" <("$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile lspb --duration 1 \
  --blend 0.7 2>&1 || true) || fail "blend refusal reason"

# LIN: the report's approach, 50 mm down onto the pick point, in mm and deg.
"$P" traj lin --mm --deg --from-pose 170,0,50,180,0,0 --to-pose 170,0,0,180,0,0 --dt 0.001 \
  --csv "$tmp/lin.csv"
head -1 "$tmp/lin.csv" | grep -q "^$header,tcp_x,tcp_y,tcp_z" || fail "lin CSV header"
python3 - "$tmp/lin.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert abs(float(rows[0]["tcp_z"]) - 0.05) < 1e-9 and abs(float(rows[-1]["tcp_z"])) < 1e-9
for r in rows:  # on the vertical line x = 0.17, y = 0
    assert abs(float(r["tcp_x"]) - 0.17) < 1e-6 and abs(float(r["tcp_y"])) < 1e-6, r
speed = max(abs(float(b["tcp_z"]) - float(a["tcp_z"])) / (float(b["t"]) - float(a["t"]))
            for a, b in zip(rows, rows[1:]))
assert speed <= 0.25 * 1.001, speed
PY
"$P" traj lin --from-pose 0.17,0,0.05,3.14159265358979,0,0 --to-pose 0.17,0,0,3.14159265358979,0,0 \
  --profile scurve --speed 0.1 | grep -q "50.000 mm" || fail "lin summary"

# LIN out of reach: exit 1 and where along the line.
set +e
"$P" traj lin --mm --deg --from-pose 170,0,50,180,0,0 --to-pose 500,0,50,180,0,0 >/dev/null \
  2>"$tmp/err.txt"
code=$?
set -e
[ $code -eq 1 ] || fail "out of reach should exit 1, got $code"
grep -q "mm along the line" "$tmp/err.txt" || fail "no location: $(cat "$tmp/err.txt")"
expect_code 2 "$P" traj lin --from-pose 0,0,0 --to-pose 0,0,0,0,0,0
expect_code 2 "$P" traj lin --from-pose 0.17,0,0.05,3.14,0,0 --to-pose 0.17,0,0,3.14,0,0 --profile cubic
echo "traj: all good"
