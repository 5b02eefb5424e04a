#!/usr/bin/env bash
# pickplace export: the contract of issue 15 and docs/export.md, end to end. Every format's file
# names and keys; the targets read back against `plan --json --samples` (joints of joint moves to
# 1e-6 rad, the TCP of lines to 1e-6 m); the gripper between approach and depart; the robot's
# controller convention or the header saying there is none (exit 0); bad requests exit 2 with
# nothing written or half-written.
source "$(dirname "$0")/lib.sh"
cd "$WORK"

"$PICKPLACE" plan --json plan.json --samples >/dev/null

# URScript: movej to every joint move's end, movel to every line's end TCP, the gripper output
# between 'approach pick' and 'depart pick'.
"$PICKPLACE" export --format urscript -o cell.script >out.txt 2>err.txt
check "urscript: exit 0, the file written, the summary names it" grep -q "wrote cell.script" out.txt
check "urscript: the unknown convention is a note on stderr" grep -q "note: robot seed6r has no known urscript joint convention" err.txt
check "urscript: ... and a header comment" grep -q "# joint convention UNKNOWN: robot seed6r" cell.script
# The TCP of every line's end, by forward kinematics of its joints (the default tool is the flange).
python3 -c '
import json; plan = json.load(open("plan.json"))
for s in plan["stages"]:
    if s["kind"] == "lin": print(*plan["samples"]["q"][s["last_sample"]])' | "$PICKPLACE" fk --batch >line_ends.jsonl
check "urscript: every target is the plan's stage end" python3 - <<'PY'
import json, math, re
plan = json.load(open("plan.json"))
line_ends = [json.loads(l)["matrix"] for l in open("line_ends.jsonl")]
text = open("cell.script").read()
assert text.startswith("def cell():") and text.rstrip().endswith("end"), text[:40]
moves = re.findall(r"(movej|movel)\((?:\[|p\[)([^\]]*)\], a=([^,]+), v=([^)]+)\)", text)
stages = [s for s in plan["stages"] if s["kind"] in ("ptp", "lin") and s["end_s"] > s["start_s"]]
assert len(moves) == len(stages) + 1, (len(moves), len(stages))
S = plan["samples"]
def rotvec_matrix(r):  # Rodrigues: I cos a + (1 - cos a) k k^T + sin a [k]x
    a = math.sqrt(sum(x * x for x in r))
    k = [x / a for x in r] if a > 0 else [1, 0, 0]
    c, s = math.cos(a), math.sin(a)
    K = [[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]]
    return [[(c if i == j else 0) + (1 - c) * k[i] * k[j] + s * K[i][j] for j in range(3)]
            for i in range(3)]
assert all(abs(a - b) < 1e-6 for a, b in zip(map(float, moves[0][1].split(",")), S["q"][0])), "start"
for (kind, values, a, v), stage in zip(moves[1:], stages):
    k = stage["last_sample"]
    vals = [float(x) for x in values.split(",")]
    if stage["kind"] == "ptp":
        assert kind == "movej", stage
        assert max(abs(x - y) for x, y in zip(vals, S["q"][k])) < 1e-6, (stage["name"], vals)
    else:
        assert kind == "movel", stage
        m = line_ends.pop(0)
        assert max(abs(vals[i] - m[i][3]) for i in range(3)) < 1e-6, (stage["name"], vals)
        assert max(abs(vals[i] - S["tcp"][k][i]) for i in range(3)) < 1e-6, (stage["name"], vals)
        R = rotvec_matrix(vals[3:])
        assert max(abs(R[i][j] - m[i][j]) for i in range(3) for j in range(3)) < 1e-6, stage["name"]
        assert abs(float(v) - 0.1) < 1e-12 and abs(float(a) - 1.0) < 1e-12, (a, v)
PY
check "urscript: the gripper closes after 'approach pick' and before 'depart pick'" python3 - <<'PY'
lines = open("cell.script").read().splitlines()
at = lambda word: next(i for i, l in enumerate(lines) if word in l)
approach, close, depart = at("stage 2: approach pick"), at("set_digital_out(0, True)"), at("stage 4: depart pick")
assert approach < close < depart, (approach, close, depart)
assert lines[close + 1].strip() == "sleep(0.5)"
assert at("stage 6: approach place") < at("set_digital_out(0, False)") < at("stage 8: depart place")
PY

# The task file's io: the output numbers, and a second output for a double-acting gripper.
printf 'io: {gripper_close: 2, gripper_open: 3}\n' | cat "$SOURCE_DIR/examples/pick_place.yaml" - >io.yaml
"$PICKPLACE" export io.yaml --format urscript -o io.script >/dev/null 2>&1
check "io: gripper_close and gripper_open drive the outputs" python3 - <<'PY'
import re
ops = re.findall(r"set_digital_out\((\d), (True|False)\)", open("io.script").read())
assert ops == [("3", "False"), ("2", "True"), ("2", "False"), ("3", "True")], ops
PY
printf 'io: {gripper_close: 8}\n' | cat "$SOURCE_DIR/examples/pick_place.yaml" - >io8.yaml
expect_fail "io: an output URScript does not have is refused" \
  "io.gripper_close: URScript's set_digital_out takes outputs 0 to 7, got 8" \
  "$PICKPLACE" export io8.yaml --format urscript -o io8.script
"$PICKPLACE" export io8.yaml --format urscript -o io8.script 2>/dev/null && rc=0 || rc=$?
check "... exit 2, nothing written" test "$rc" = 2 -a ! -e io8.script
printf 'io: {gripper_clse: 1}\n' | cat "$SOURCE_DIR/examples/pick_place.yaml" - >iotypo.yaml
expect_fail "io: a misspelt key names file:line:col and suggests" \
  "iotypo.yaml:[0-9]+:[0-9]+: io.gripper_clse: unknown key 'gripper_clse'.*did you mean 'gripper_close'" \
  "$PICKPLACE" export iotypo.yaml --format urscript -o x.script

# RAPID: a module with the tool, jointtargets, robtargets, speeds; MoveAbsJ, MoveL.
"$PICKPLACE" export --format rapid -o Cell.mod >/dev/null 2>&1
check "rapid: a MODULE with tooldata, jointtarget, robtarget, speeddata, MoveAbsJ, MoveL" python3 - <<'PY'
import json, re
text = open("Cell.mod").read()
assert text.startswith("MODULE Cell\n") and text.rstrip().endswith("ENDMODULE")
for word in ["PERS tooldata", "CONST jointtarget", "CONST robtarget", "CONST speeddata",
             "MoveAbsJ", "MoveL", "PROC main()", "SetDO do0, 1;", "WaitTime 0.5;", "fine"]:
    assert word in text, word
plan = json.load(open("plan.json"))
S = plan["samples"]
jt = dict(re.findall(r"CONST jointtarget (\w+) := \[\[([^\]]*)\]", text))
for i, s in enumerate(plan["stages"]):
    if s["kind"] == "ptp":
        deg = [float(x) for x in jt[f"jStage{i + 1}"].split(",")]
        assert max(abs(d * 3.141592653589793 / 180 - q) for d, q in zip(deg, S["q"][s["last_sample"]])) < 1e-6
        T = re.search(rf"MoveAbsJ jStage{i + 1}, v1000 \\T:=([^,]+),", text).group(1)
        assert abs(float(T) - (s["end_s"] - s["start_s"])) < 1e-6, (T, s)
rt = dict(re.findall(r"CONST robtarget (\w+) := \[\[([^\]]*)\]", text))
for i, s in enumerate(plan["stages"]):
    if s["kind"] == "lin":
        mm = [float(x) for x in rt[f"pStage{i + 1}"].split(",")]
        p = S["tcp"][s["last_sample"]]
        assert max(abs(mm[k] * 1e-3 - p[k]) for k in range(3)) < 1e-6, (mm, p)
PY

# KRL: -o NAME.src writes NAME.src and NAME.dat.
"$PICKPLACE" export --format krl -o cell.src >/dev/null 2>&1
check "krl: NAME.src and NAME.dat" test -s cell.src -a -s cell.dat
check "krl: DEF/DEFDAT, PTP/LIN, \$VEL/\$ACC, E6AXIS/E6POS, exact stops" python3 - <<'PY'
src, dat = open("cell.src").read(), open("cell.dat").read()
assert "DEF cell( )" in src and src.rstrip().endswith("END")
assert "DEFDAT cell" in dat and dat.rstrip().endswith("ENDDAT")
for word in ["PTP XSTART", "PTP XSTAGE1", "LIN XSTAGE2", "$VEL.CP = 0.1", "$ACC.CP = 1",
             "$VEL_AXIS[1] = 50", "$ACC_AXIS[6] = 25", "$OUT[1] = TRUE", "WAIT SEC 0.5",
             "$TOOL = TPICKPLACE"]:
    assert word in src, word
assert "C_DIS" not in src and "C_PTP" not in src, "no zones: exact stops"
for word in ["DECL E6AXIS XSTAGE1={A1 ", "DECL E6POS XSTAGE2={X 170,Y 0,Z 0,", "DECL FRAME TPICKPLACE"]:
    assert word in dat, word
PY
expect_fail "krl without a .src name" "KRL writes NAME.src and NAME.dat" \
  "$PICKPLACE" export --format krl -o cell.krl
expect_fail "krl with a name KRL cannot hold" "'my-cell' cannot name a KRL program" \
  "$PICKPLACE" export --format krl -o my-cell.src
check "... and nothing written" test ! -e my-cell.src -a ! -e my-cell.dat

# JointTrajectory: every sample, the last at the cycle time; --dt.
"$PICKPLACE" export --format jointtrajectory -o traj.json >/dev/null 2>&1
check "jointtrajectory: joint_names, points with positions/velocities/accelerations/time_from_start" python3 - <<'PY'
import json
d = json.load(open("traj.json")); plan = json.load(open("plan.json"))
assert d["joint_names"] == ["j1", "j2", "j3", "j4", "j5", "j6"]
pts = d["points"]
assert len(pts) == plan["sample_count"], (len(pts), plan["sample_count"])
for p, q in zip(pts, plan["samples"]["q"]):
    assert set(p) >= {"positions", "velocities", "accelerations", "time_from_start"}
    assert max(abs(a - b) for a, b in zip(p["positions"], q)) < 1e-12
t = [p["time_from_start"]["sec"] + p["time_from_start"]["nanosec"] * 1e-9 for p in pts]
assert all(b > a for a, b in zip(t, t[1:]))
assert all(0 <= p["time_from_start"]["nanosec"] < 10**9 for p in pts)
assert abs(t[-1] - plan["cycle_time_s"]) < 1e-9, (t[-1], plan["cycle_time_s"])
PY
"$PICKPLACE" export --format jointtrajectory --dt 0.01 -o - 2>/dev/null >traj10.json
check "jointtrajectory --dt 0.01 to stdout: 10 ms points, the last at the cycle time" python3 - <<'PY'
import json
d = json.load(open("traj10.json")); plan = json.load(open("plan.json"))
t = [p["time_from_start"]["sec"] + p["time_from_start"]["nanosec"] * 1e-9 for p in d["points"]]
assert 1000 < len(t) < 1200, len(t)
assert abs(t[1] - 0.01) < 1e-9 and abs(t[-1] - plan["cycle_time_s"]) < 1e-6
PY

# ur5: its URScript convention is known: no note, no UNKNOWN in the header.
cat >ur5.yaml <<'YAML'
robot: ur5
units: {length: mm, angle: deg}
tool: {xyz: [0, 0, 100], rpy: [0, 0, 0]}
home: [0, -90, 90, -90, -90, 0]
objects:
  - {name: box, size: [40, 40, 40], at: {xyz: [-400, -150, 50]}}
tasks:
  - {pick: box, place: {xyz: [-400, 150, 50]}, approach: 80}
YAML
"$PICKPLACE" export ur5.yaml --format urscript -o ur5.script >/dev/null 2>err.txt
check "ur5: the UR convention, no note" bash -c '! grep -q note err.txt && grep -q "joint convention: ur5.s own" ur5.script && ! grep -q UNKNOWN ur5.script'
check "ur5: set_tcp holds the task's 100 mm tool" grep -q "set_tcp(p\[0, 0, 0.1, 0, 0, 0\])" ur5.script
"$PICKPLACE" export ur5.yaml --format jointtrajectory -o ur5.json >/dev/null 2>&1
check "ur5: the ROS driver's joint names" python3 -c '
import json; n = json.load(open("ur5.json"))["joint_names"]
assert n == ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"], n'
"$PICKPLACE" export ur5.yaml --format krl -o ur5.src >/dev/null 2>err.txt
check "ur5 as KRL: no KUKA convention, exit 0, said in the header and on stderr" bash -c 'grep -q "; joint convention UNKNOWN: robot ur5" ur5.src && grep -q "no known krl" err.txt'

# The library's arms with a known controller convention (robots/*.yaml `controllers:`): the
# maker's own, no UNKNOWN in the header.
sed 's/^robot: ur5$/robot: ur5e/' ur5.yaml >ur5e.yaml
"$PICKPLACE" export ur5e.yaml --format urscript -o ur5e.script >/dev/null 2>err.txt
check "ur5e: the UR convention" bash -c '! grep -q note err.txt && grep -q "joint convention: ur5e.s own" ur5e.script && ! grep -q UNKNOWN ur5e.script'
sed 's/^robot: ur5$/robot: abb_irb120/; s/^home: .*/home: [0, 0, 0, 0, 90, 0]/; s/-400, -150, 50/350, -150, 100/; s/-400, 150, 50/350, 150, 100/' \
  ur5.yaml >irb120.yaml
"$PICKPLACE" export irb120.yaml --format rapid -o irb120.mod >/dev/null 2>err.txt
check "abb_irb120: ABB's convention in RAPID" bash -c 'grep -q "joint convention: abb_irb120.s own" irb120.mod && ! grep -q UNKNOWN irb120.mod'
sed 's/^robot: abb_irb120$/robot: kuka_kr6_r900/; s/^home: .*/home: [0, -90, 90, 0, 90, 0]/; s/350, -150, 100/500, -150, 100/; s/350, 150, 100/500, 150, 100/' \
  irb120.yaml >kr6.yaml
"$PICKPLACE" export kr6.yaml --format krl -o kr6.src >/dev/null 2>err.txt
check "kuka_kr6_r900: KUKA's convention in KRL" bash -c 'grep -q "joint convention: kuka_kr6_r900.s own" kr6.src && ! grep -q UNKNOWN kr6.src'

# Bad requests: exit 2, the formats listed; unwritable outputs; nothing half-written.
expect_fail "an unknown format lists the formats" "'gcode' is not an export format; the formats are urscript, rapid, krl, jointtrajectory" \
  "$PICKPLACE" export --format gcode -o x.nc
"$PICKPLACE" export --format gcode -o x.nc 2>/dev/null && rc=0 || rc=$?
check "... exit 2" test "$rc" = 2
expect_fail "an output in a folder that does not exist" "nosuch/x.script: cannot write" \
  "$PICKPLACE" export --format urscript -o nosuch/x.script
"$PICKPLACE" export --format urscript -o nosuch/x.script 2>/dev/null && rc=0 || rc=$?
check "... exit 2" test "$rc" = 2
mkdir -p adir.script
expect_fail "an output that is a folder" "adir.script: is a folder" \
  "$PICKPLACE" export --format urscript -o adir.script
echo OLD >keep.src
mkdir -p keep.dat
expect_fail "krl: a .dat that cannot be written fails before anything is written" "keep.dat: is a folder" \
  "$PICKPLACE" export --format krl -o keep.src
check "... and keep.src is as it was" test "$(cat keep.src)" = OLD
printf 'io: {gripper_close: 0}\n' | cat "$SOURCE_DIR/examples/pick_place.yaml" - >io0.yaml
echo OLD >io0.src; echo OLD >io0.dat
expect_fail "krl: output 0 (KRL counts from 1) is refused" "KRL's \\\$OUT takes outputs 1 to 4096, got 0" \
  "$PICKPLACE" export io0.yaml --format krl -o io0.src
check "... and neither file is touched" test "$(cat io0.src io0.dat)" = "$(printf 'OLD\nOLD')"
cat >far.yaml <<'YAML'
robot: seed6r
units: {length: mm, angle: deg}
objects: [{name: cube, size: [20, 20, 20], at: {xyz: [900, 0, 0]}}]
tasks: [{pick: cube, place: {xyz: [0, 170, 0]}}]
YAML
echo OLD >far.script
"$PICKPLACE" export far.yaml --format urscript -o far.script 2>/dev/null && rc=0 || rc=$?
check "a plan that fails exits 1 and leaves the output as it was" test "$rc" = 1 -a "$(cat far.script)" = OLD
check "no temporary files are left behind" test "$(ls -A | grep -c '\.tmp-')" = 0

finish
