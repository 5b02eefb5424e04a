#!/usr/bin/env bash
# URDF robots end to end: --robot FILE.urdf and --tip on fk, ik and robot show; refusals with
# their sentences and exit code 2; robot export to URDF and DH YAML and back; a task file whose
# robot is a URDF.
source "$(dirname "$0")/lib.sh"
DATA="$SOURCE_DIR/tests/data/urdf"

# FK of the fixture at q = 0, composed by hand: world_to_base, the joint origins, the tool.
"$PICKPLACE" fk --json --robot "$DATA/arm_fixed.urdf" 0 0 0 0 0 0 >"$WORK/fk.json" 2>"$WORK/fk.err"
check "fk --robot arm.urdf: the chain composed with the fixed joints" python3 - "$WORK/fk.json" <<'PY'
import json, math, sys
m = json.load(open(sys.argv[1]))["matrix"]
c, s = math.cos(0.3), math.sin(0.3)
# Along the arm at q = 0 (in the base_link frame): (0.1 + 0.15 + 0.05 + 0.02, 0.05 - 0.05, 0.1 + 0.1 + 0.3 + 0.05)
x, y, z = 0.32, 0.0, 0.55
expected = [0.1 + c * x - s * y, 0.2 + s * x + c * y, 0.05 + z]
for r in range(3):
    assert abs(m[r][3] - expected[r]) < 1e-12, (r, m[r][3], expected[r])
# tool0 is turned 90 deg about y: its z axis points along the arm's x (turned by 0.3 about z).
assert abs(m[0][2] - c) < 1e-12 and abs(m[1][2] - s) < 1e-12 and abs(m[2][2]) < 1e-12, m
PY
check "a side file beside the URDF: no warning about acceleration limits" \
  bash -c '! grep -q "acceleration" "$0"' "$WORK/fk.err"
check "a mesh not on this machine is a warning" grep -q "warning: .*2 mesh files not found" "$WORK/fk.err"

# The ROS-style file: several tips after joint 6, defaults for acceleration and jerk: warnings.
"$PICKPLACE" robot show --robot "$DATA/ros_tips.urdf" >"$WORK/show.txt" 2>"$WORK/show.err"
check "robot show: the chain, from the root to the last joint's link" \
  grep -q "general chain from .*ros_tips.urdf: link world to link l6" "$WORK/show.txt"
check "robot show: a continuous joint gets +-360 deg" grep -qE "j6 +revolute .* -360.00 +360.00" "$WORK/show.txt"
check "several tips: warned, naming them" grep -q "several tips after joint 'j6' (ee_link, tool0)" "$WORK/show.err"
check "no acceleration limits: the defaults, warned" \
  grep -q "no acceleration or jerk limit for joints j1, j2, j3, j4, j5, j6" "$WORK/show.err"
"$PICKPLACE" robot show --json --robot "$DATA/ros_tips.urdf" --tip tool0 >"$WORK/show.json" 2>/dev/null
check "--tip tool0" python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["tip_link"]=="tool0" and j["convention"]=="chain", j["tip_link"]' "$WORK/show.json"

expect_fail "a tree without --tip names its tips" \
  "tree.urdf: the URDF is a tree with several tips \(camera, tool0\): --tip LINK" \
  "$PICKPLACE" fk --robot "$DATA/tree.urdf" 0 0 0 0 0 0
check "a tree with --tip is read" "$PICKPLACE" fk --robot "$DATA/tree.urdf" --tip tool0 0 0 0 0 0 0
expect_fail "mimic joints are refused" "mimic.urdf: joint 'j6': mimics joint 'j5': pickplace moves" \
  "$PICKPLACE" fk --robot "$DATA/mimic.urdf" 0 0 0 0 0 0
expect_fail "a chain of 5 joints is refused" "has 5 moving joints \(j1, j2, j3, j4, j5\): pickplace plans for 6-DOF arms and needs exactly 6" \
  "$PICKPLACE" fk --robot "$DATA/arm_fixed.urdf" --tip l5 0 0 0 0 0 0
printf '<robot name="x"><link name="a"/><joint name="j" type="revolute"><parent link="a"/></joint></robot>' >"$WORK/broken.urdf"
expect_fail "a broken URDF names the file" "broken.urdf: cannot read the URDF: " \
  "$PICKPLACE" fk --robot "$WORK/broken.urdf" 0 0 0 0 0 0
set +e
"$PICKPLACE" fk --robot "$DATA/mimic.urdf" 0 0 0 0 0 0 2>/dev/null
status=$?
set -e
check "a refused URDF exits 2 (bad input)" test "$status" -eq 2

# The closed form from the URDF's geometry: the fixture is of the spherical-wrist class.
"$PICKPLACE" fk --json --robot "$DATA/arm_fixed.urdf" 0.4 -0.3 0.5 0.6 -0.7 0.8 >"$WORK/target.json" 2>/dev/null
matrix=$(python3 -c 'import json,sys; print(" ".join(str(v) for r in json.load(open(sys.argv[1]))["matrix"] for v in r))' "$WORK/target.json")
"$PICKPLACE" ik --json --all --robot "$DATA/arm_fixed.urdf" --matrix "$matrix" >"$WORK/ik.json" 2>/dev/null
check "ik on the URDF arm: eight closed-form solutions, the one we came from among them" python3 - "$WORK/ik.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["solver"] == "analytic", j["solver"]
sols = j["solutions"]
assert len({s["branch"] for s in sols}) == 8, [s["branch"] for s in sols]  # (+ 2 pi representatives)
q0 = [0.4, -0.3, 0.5, 0.6, -0.7, 0.8]
assert any(max(abs(a - b) for a, b in zip(s["q"], q0)) < 1e-9 for s in sols), [s["q"] for s in sols]
PY

# robot export: seed6r as URDF (and its limits file) and back; FK identical to the DH file.
check "robot export --format urdf" "$PICKPLACE" robot export --robot seed6r --format urdf -o "$WORK/seed6r.urdf"
check "the limits side file is written beside it" test -s "$WORK/seed6r.limits.yaml"
check "check_urdf-valid XML" python3 -c 'import sys, xml.dom.minidom as m; m.parse(sys.argv[1])' "$WORK/seed6r.urdf"
q="0.3 -0.4 0.5 0.2 -0.7 1.1"
"$PICKPLACE" fk --json --robot seed6r $q >"$WORK/a.json"
"$PICKPLACE" fk --json --robot "$WORK/seed6r.urdf" $q >"$WORK/b.json" 2>"$WORK/b.err"
check "the exported URDF reads back without warnings" test ! -s "$WORK/b.err"
check "FK of the exported URDF equals the DH file's (1e-12 m)" python3 - "$WORK/a.json" "$WORK/b.json" <<'PY'
import json, sys
a, b = (json.load(open(p))["matrix"] for p in sys.argv[1:3])
assert max(abs(a[r][c] - b[r][c]) for r in range(4) for c in range(4)) < 1e-12
PY
check "robot export --format dh-yaml of a URDF" \
  "$PICKPLACE" robot export --robot "$DATA/arm_fixed.urdf" --format dh-yaml -o "$WORK/arm.yaml"
"$PICKPLACE" fk --json --robot "$WORK/arm.yaml" $q >"$WORK/c.json"
"$PICKPLACE" fk --json --robot "$DATA/arm_fixed.urdf" $q >"$WORK/d.json" 2>/dev/null
check "the DH rows reproduce the URDF chain" python3 - "$WORK/c.json" "$WORK/d.json" <<'PY'
import json, sys
a, b = (json.load(open(p))["matrix"] for p in sys.argv[1:3])
assert max(abs(a[r][c] - b[r][c]) for r in range(4) for c in range(4)) < 1e-9
PY
echo "keep" >"$WORK/keep.yaml"
expect_fail "a prismatic chain has no DH file: the reason" "joint 3 \(j3\) is prismatic" \
  "$PICKPLACE" robot export --robot "$DATA/prismatic.urdf" --format dh-yaml -o "$WORK/keep.yaml"
check "a refused export leaves the file as it was" grep -qx keep "$WORK/keep.yaml"
expect_fail "diagram refuses a general chain with the reason" "general chain \(URDF\)" \
  "$PICKPLACE" diagram --robot "$DATA/arm_fixed.urdf" -o "$WORK/arm.svg"

# A task file whose robot is a URDF (relative to the task file's folder).
mkdir -p "$WORK/cell"
cp "$DATA/arm_fixed.urdf" "$DATA/arm_fixed.limits.yaml" "$WORK/cell/"
cat >"$WORK/cell/task.yaml" <<'YAML'
robot: arm_fixed.urdf
units: {length: mm, angle: deg}
objects: []
program:
  - movej: [20, -10, 10, 0, 30, 0]
  - movej: home
YAML
check "a task file takes robot: arm.urdf" "$PICKPLACE" plan "$WORK/cell/task.yaml" --json "$WORK/plan.json"
check "its plan is the URDF robot's" python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
assert j["ok"] is True and j["robot"] == "arm_fixed", (j.get("ok"), j.get("robot"))' "$WORK/plan.json"

# The warnings of a task file's URDF reach stderr as they do for --robot (here: no side file).
mkdir -p "$WORK/bare"
cp "$DATA/arm_fixed.urdf" "$WORK/bare/"
cp "$WORK/cell/task.yaml" "$WORK/bare/task.yaml"
"$PICKPLACE" plan "$WORK/bare/task.yaml" >/dev/null 2>"$WORK/bare.err"
check "a task file's URDF without side file: the default limits are warned" \
  grep -q "warning: .*arm_fixed.urdf: .*no acceleration or jerk limit" "$WORK/bare.err"
"$PICKPLACE" plan "$WORK/cell/task.yaml" >/dev/null 2>"$WORK/cell.err"
check "with its side file: no warning about the limits" \
  bash -c '! grep -q "acceleration" "$0"' "$WORK/cell.err"

# robot_tip: a tree URDF in a task file, and the key refused for a robot that is no URDF.
cp "$DATA/tree.urdf" "$WORK/cell/"
sed -e 's/^robot: arm_fixed.urdf$/robot: tree.urdf/' "$WORK/cell/task.yaml" >"$WORK/cell/tree_notip.yaml"
sed -e 's/^robot: arm_fixed.urdf$/robot: tree.urdf\nrobot_tip: tool0/' "$WORK/cell/task.yaml" >"$WORK/cell/tree_task.yaml"
check "a task file takes robot_tip for a tree URDF" \
  "$PICKPLACE" plan "$WORK/cell/tree_task.yaml" --json "$WORK/tree_plan.json"
expect_fail "a tree URDF in a task file without robot_tip names its tips" \
  "robot: .*several tips \(camera, tool0\)" "$PICKPLACE" plan "$WORK/cell/tree_notip.yaml"
printf 'robot: seed6r\nrobot_tip: tool0\nobjects: []\nprogram:\n  - movej: home\n' >"$WORK/cell/bad_tip.yaml"
expect_fail "robot_tip for a built-in robot" "robot_tip: applies to a URDF robot only" \
  "$PICKPLACE" plan "$WORK/cell/bad_tip.yaml"

finish
