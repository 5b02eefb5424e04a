#!/usr/bin/env bash
# pickplace simulate checks the arm's links (collision/arm_collision.hpp): a program that folds the
# arm down into the table, or sweeps the forearm through an object, exits 1 with the link,
# the obstacle, the penetration and the stage named; the examples stay clean.
source "$(dirname "$0")/lib.sh"
cd "$WORK"

# The TCP stays above the table (the planner accepts it); the elbow goes 10 mm into it.
cat >folded.yaml <<'YAML'
robot: seed6r
table: {z: -20}
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}}
program:
  - movej: [0, 120, -90, 0, 0, 0]
  - movej: home
YAML
# The planner checks the links too (docs/collision.md): the same sentence, exit code 1
# (--no-avoid: the straight move as written; routing would first look for a way around).
expect_fail "plan refuses the folded program, naming the link, the table and the stage" \
  "link 2 \(j2\) hits the table \(penetration 10\.0 mm\) at t = [0-9.]+ s in stage '" \
  "$PICKPLACE" plan folded.yaml --no-avoid
check "plan exits 1 on a collision" \
  bash -c '"$0" plan folded.yaml --no-avoid 2>/dev/null; test $? -eq 1' "$PICKPLACE"
expect_code "with routing on, a goal in the table is refused naming the table and the stage" 1 \
  "stage 'movej joints': the joint move to joints runs into the table .*the goal collides with the table" \
  "$PICKPLACE" plan folded.yaml
expect_fail "a link in the table fails the run, naming the link, the table and the stage" \
  "link 2 \(j2\) hits the table \(penetration 10\.0 mm\) at t = [0-9.]+ s in stage '" \
  "$PICKPLACE" simulate folded.yaml --no-avoid --json folded.json
check "the run's JSON has the link violation" python3 - <<'PY'
import json
d = json.load(open("folded.json"))
assert d["ok"] is False
texts = [v["message"] for v in d["violations"]]
assert any("link 3 (j3) hits the table" in t for t in texts), texts
# Each contact names its part, its depth and its span, in the violations and the events alike.
# (once per stage: down into the table, then back up out of it)
link2 = [v for v in d["violations"] if v.get("part") == "link 2 (j2)"]
assert [v["stage"] for v in link2] == [0, 1], d["violations"]
v = link2[0]
assert abs(v["depth_m"] - 0.010) < 5e-5, v
assert v["t"] <= v["contact_to_s"] and v["object"] is None, v
assert any(e["event"] == "violation" and e.get("part") == "link 2 (j2)"
           and e["contact_to_s"] == v["contact_to_s"] for e in d["events"]), d["events"]
PY

# A post where the forearm stands at home.
cat >post.yaml <<'YAML'
robot: seed6r
table: {z: -20}
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}}
  - {name: post, size: [40, 40, 360], at: {xyz: [-70, 0, 340], rpy: [180, 0, 0]}}
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
    approach: 50
YAML
expect_fail "a link through an object fails the run, naming the link and the object" \
  "link 3 \(j3\) hits object 'post' \(penetration [0-9.]+ mm\)" "$PICKPLACE" simulate post.yaml \
  --no-avoid

"$PICKPLACE" simulate --json run.json >sim.txt
check "the default program: no link collision, arm_clearance_m in the JSON and the summary" \
  python3 - <<'PY'
import json
d = json.load(open("run.json"))
assert d["ok"] is True, d["violations"]
# The flange face 20 mm above the table while it grips the 20 mm cube.
assert abs(d["arm_clearance_m"] - 0.020) < 1e-6, d["arm_clearance_m"]
at = d["arm_clearance_at"]
assert at["link"] == "link 5 (j5)" and at["obstacle"] == "table", at
assert "closest link to an obstacle: 20.0 mm, link 5 (j5) to the table" in open("sim.txt").read()
PY
finish
