#!/usr/bin/env bash
# pickplace fk, fk --batch and robot show, end to end.
source "$(dirname "$0")/lib.sh"

# The report's FK check 2, to the printed digits (positions in mm).
"$PICKPLACE" fk --json 1 -0.5 0.5 0.66 -0.9 1.5 >"$WORK/fk.json"
check "fk --json matrix matches the report" python3 - "$WORK/fk.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["matrix"]
expected = [-81.660244, -63.693911, 392.136806]
assert len(m) == 4 and all(len(r) == 4 for r in m), m
for r in range(3):
    assert abs(m[r][3] * 1e3 - expected[r]) < 1e-6, (r, m[r][3])
assert m[3] == [0, 0, 0, 1]
PY

check "fk for people shows mm and degrees" bash -c '"$PICKPLACE" fk --deg 0 0 0 0 0 0 | grep -q "x 20.000000  y 0.000000  z 340.000000"'

# Batch: two good lines, one malformed; the run goes on and exits non-zero.
printf '0 0 0 0 0 0\n0.1, 0.1, 0.0193, 0.1193, 0, 0\nnot numbers here\n1 2 3\n' >"$WORK/in.txt"
set +e
"$PICKPLACE" fk --batch <"$WORK/in.txt" >"$WORK/batch.jsonl"
status=$?
set -e
check "fk --batch exits non-zero after a malformed line" test "$status" -ne 0
check "fk --batch gives one object per line" python3 - "$WORK/batch.jsonl" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
assert len(lines) == 4, lines
assert abs(lines[0]["matrix"][2][3] - 0.340) < 1e-12
assert abs(lines[1]["matrix"][0][3] - 0.048352424) < 1e-9
assert "error" in lines[2] and "error" in lines[3]
assert "expected 6 numbers, got 3" in lines[3]["error"], lines[3]
PY

# Round-trip digits: the JSON must carry full double precision.
check "fk --json numbers round-trip a double" python3 - "$WORK/fk.json" <<'PY'
import json, sys
text = open(sys.argv[1]).read()
m = json.loads(text)["matrix"]
assert repr(m[0][3]) in text, (repr(m[0][3]))
PY

expect_fail "fk with five joint values" "expected 6 numbers, got 5" "$PICKPLACE" fk 1 2 3 4 5
expect_fail "fk with an unknown robot" "unknown robot 'nosuch'" "$PICKPLACE" fk --robot nosuch 0 0 0 0 0 0

# robot show --json: the contract keys in SI.
"$PICKPLACE" robot show --robot puma560 --json >"$WORK/robot.json"
check "robot show --json has the contract keys" python3 - "$WORK/robot.json" <<'PY'
import json, math, sys
r = json.load(open(sys.argv[1]))
assert r["name"] == "puma560" and r["convention"] == "standard"
assert len(r["joints"]) == 6
for key in ("name", "min", "max", "max_velocity", "max_acceleration", "max_jerk"):
    assert key in r["joints"][0], key
assert abs(r["joints"][0]["max"] - math.radians(160)) < 1e-12
assert abs(r["joints"][3]["min"] + math.radians(266)) < 1e-12
PY
check "robot show for people" bash -c '"$PICKPLACE" robot show | grep -q "modified (Craig)"'

# A robot file from disk, with an error that names file, line and field.
cat >"$WORK/bad.yaml" <<'YAML'
name: bad
convention: standard
joints:
  - {alpha: 0, a: 0, d: 60, min: -180, max: 180, max_velocity: -1, max_acceleration: 1, max_jerk: 1}
YAML
expect_fail "robot file error names file, line and field" "bad.yaml:4:.*joints\[0\].max_velocity: must be > 0" \
  "$PICKPLACE" robot show --robot "$WORK/bad.yaml"
check "--version" bash -c '"$PICKPLACE" --version | grep -q "pickplace 0"'
check "fk --help" bash -c '"$PICKPLACE" fk --help | grep -q -- "--batch"'
finish
