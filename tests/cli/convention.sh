#!/usr/bin/env bash
# Issue 18, the rest of the CLI convention (hardening.sh has the first part): robot files that
# are not UTF-8, absurd targets and tools in task and robot files, --robot of plan/simulate, the
# quaternion of traj --csv, no noise in the slow-down warnings, and what held (one answer per
# --batch line, byte-identical outputs run to run).
source "$(dirname "$0")/lib.sh"
cd "$WORK"
P=$PICKPLACE
ROBOTS=$SOURCE_DIR/robots

# --- robot and joint names that are not UTF-8: refused where they are read ---
python3 - "$ROBOTS/seed6r.yaml" <<'PY'
import sys
text = open(sys.argv[1], "rb").read()
open("bad_name.yaml", "wb").write(text.replace(b"name: seed6r", b"name: seed\xff6r", 1))
open("bad_joint.yaml", "wb").write(text.replace(b"{name: j3,", b"{name: j\xc3,", 1))
PY
line_of() { grep -a -n "$2" "$1" | head -1 | cut -d: -f1; }
name_line=$(line_of bad_name.yaml '^name: seed')
joint_line=$(line_of bad_joint.yaml 'a: 150')
for cmd in "robot show --robot bad_name.yaml" "robot show --json --robot bad_name.yaml" \
           "ik --robot bad_name.yaml --pose 0.17,0,0,3.14,0,0" "fk --json --robot bad_name.yaml 0 0 0 0 0 0" \
           "plan --robot bad_name.yaml --json plan_bad.json"; do
  # shellcheck disable=SC2086
  expect_code "$cmd: a robot name that is not UTF-8 is bad input at its line" 2 \
    "bad_name.yaml:$name_line:11: .*not UTF-8" "$P" $cmd
done
expect_code "robot show --json: a joint name that is not UTF-8" 2 \
  "bad_joint.yaml:$joint_line:[0-9]+: .*not UTF-8" "$P" robot show --json --robot bad_joint.yaml
check "plan --robot BAD --json answers ok false with the robot file's line" python3 -c "
import json; d = json.load(open('plan_bad.json'))
assert d['ok'] is False and 'bad_name.yaml:$name_line:11' in d['error']['message'], d"

# --- absurd targets and tools: IK never says yes to them ---
cube='robot: seed6r
units: {length: mm, angle: deg}
objects:
  - name: cube
    size: [20, 20, 20]
    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}'
printf '%s\ntasks:\n  - pick: cube\n    place: {xyz: [1e308, 0, 0], rpy: [180, 0, 0]}\n' "$cube" >far_place.yaml
for cmd in plan simulate; do
  expect_code "$cmd of a place at 1e308 mm is refused at its line, not planned" 2 \
    "far_place.yaml:9:18: tasks\[0\]\.place\.xyz: 1e\+308 mm is more than 1e\+06 m from the origin" \
    "$P" $cmd far_place.yaml
done
python3 - "$ROBOTS/seed6r.yaml" <<'PY'
import sys
text = open(sys.argv[1]).read()
open("far_tool_robot.yaml", "w").write(
    text.replace("tool: {xyz: [0, 0, 0]", "tool: {xyz: [0, 0, 1e308]", 1))
PY
tool_line=$(line_of far_tool_robot.yaml '^tool:')
for cmd in "ik --robot far_tool_robot.yaml --mm --deg --pose 170,0,0,180,0,0" "robot show --robot far_tool_robot.yaml"; do
  # shellcheck disable=SC2086
  expect_code "$cmd: a robot file's tool at 1e308 mm is refused at its line" 2 \
    "far_tool_robot.yaml:$tool_line:[0-9]+: tool\.xyz: 1e\+308 mm is more than" "$P" $cmd
done

# --- plan and simulate take --robot (the file's tool stays) ---
"$P" plan --robot ur5e --json plan_ur5e.json >/dev/null
check "plan --robot ur5e plans the default program with ur5e" python3 -c '
import json; d = json.load(open("plan_ur5e.json")); assert d["ok"] is True and d["robot"] == "ur5e", d'
# The ur5 at the program's home (q = 0) has its wrist below the table top: the collision pass
# says so instead of planning through it.
expect_code "plan --robot ur5: the start in the table is refused, naming it" 1 \
  "the start collides with the table" "$P" plan --robot ur5
"$P" plan --json plan_default.json >/dev/null
"$P" simulate --robot seed6r --json sim_seed6r.json >/dev/null
"$P" simulate --json sim_default.json >/dev/null
check "simulate --robot seed6r is the default program's own robot: the same run" \
  cmp -s sim_seed6r.json sim_default.json
expect_code "plan --robot NOSUCH names the robot" 2 "unknown robot 'nosuch'" "$P" plan --robot nosuch

# --- traj --csv: the quaternion's sign is continuous from sample to sample ---
"$P" traj lin --mm --deg --from-pose 170,0,50,180,0,-170 --to-pose 170,0,0,180,0,170 \
  --rotation-speed 90 --csv lin.csv
check "traj lin --csv through yaw 180: no quaternion sign flip between samples" python3 - <<'PY'
import csv
rows = list(csv.DictReader(open("lin.csv")))
assert len(rows) > 10
q = [[float(r[k]) for k in ("tcp_qw", "tcp_qx", "tcp_qy", "tcp_qz")] for r in rows]
assert all(sum(a * b for a, b in zip(p, n)) > 0 for p, n in zip(q, q[1:]))
assert {int(r["stage"]) for r in rows} == {0} and {float(r["gripper"]) for r in rows} == {0.0}
PY

# --- slow-down warnings only when they matter: a 60 mm tool slows the lines by 0.06 % (said on
# every line before, "0.600335 s instead of 0.600000 s"), a 100 mm tool by 3 % (said) ---
for tool in 60 100; do
  sed "s/tool: {xyz: \[0, 0, 0\]/tool: {xyz: [0, 0, $tool]/" "$SOURCE_DIR/examples/pick_place.yaml" >tool$tool.yaml
  "$P" plan tool$tool.yaml --json tool$tool.json >/dev/null
done
check "no slow-down warning for rounding (60 mm tool); one with enough digits when it matters (100 mm)" \
  python3 - <<'PY2'
import json, re
def slowdowns(name):
    out = []
    for w in json.load(open(name))["warnings"]:
        m = re.search(r"([0-9.]+) s instead of ([0-9.]+) s", w)
        if m:
            out.append((float(m.group(1)), float(m.group(2))))
    return out
assert slowdowns("tool60.json") == [], slowdowns("tool60.json")
big = slowdowns("tool100.json")
assert big and all(longer - nominal > 1e-3 * nominal for longer, nominal in big), big
PY2

# --- unit slips in a size or a tool: a warning, and the note of the failure they cause ---
printf '%s\ntasks:\n  - pick: cube\n    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}\n' \
  "${cube/size: \[20, 20, 20\]/size: [0.02, 0.02, 0.02]}" >tiny.yaml
"$P" plan tiny.yaml >tiny.txt
check "a 0.02 mm object is called implausibly small" grep -q "warning: object 'cube' measures 0.02 mm .*implausibly small" tiny.txt
printf '%s\ntool: {xyz: [0, 0, 5000]}\ntasks:\n  - pick: cube\n    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}\n' \
  "$cube" >long_tool.yaml
expect_code "a 5000 mm tool: out of reach, with the note that it looks like a unit slip" 1 \
  "out of reach .*; note: the tool reaches 5000 mm from the flange" "$P" plan long_tool.yaml

# --- what held: one answer per --batch line, byte-identical outputs run to run ---
python3 - <<'PY'
import random
random.seed(18)
with open("mixed.txt", "w") as f:
    for i in range(3000):
        k = i % 5
        if k == 0:
            f.write("1 0 0 0.17  0 -1 0 0  0 0 -1 0.05  0 0 0 1\n")
        elif k == 1:
            f.write("1 0 0 5  0 1 0 0  0 0 1 0  0 0 0 1\n")  # out of reach
        elif k == 2:
            f.write("garbage %d\n" % i)
        elif k == 3:
            f.write("\n")
        else:
            f.write("%s\n" % " ".join(str(random.uniform(-1, 1)) for _ in range(16)))
PY
set +e; "$P" ik --batch <mixed.txt >mixed.jsonl; set -e
check "ik --batch: one answer per non-blank line, each with its line number" python3 - <<'PY'
import json
lines = open("mixed.txt").read().split("\n")[:-1]
answers = [json.loads(l) for l in open("mixed.jsonl")]
want = [i + 1 for i, l in enumerate(lines) if l.strip()]
assert [a["line"] for a in answers] == want, (len(answers), len(want))
PY
"$P" plan --csv a.csv --json a.json >/dev/null
"$P" plan --csv b.csv --json b.json >/dev/null
check "plan writes byte-identical CSV and JSON run to run" bash -c 'cmp -s a.csv b.csv && cmp -s a.json b.json'

finish
