#!/usr/bin/env bash
# pickplace plan checks the cell (docs/collision.md): the example post and shelf cells plan clean
# with clearance_m and an empty "collisions" in the JSON and simulate without a violation; a post
# in the way fails plan with exit code 1, the sentence naming the task, the stage, the part, the
# obstacle, the time and the depth, and "collisions" in the failure JSON; an STL obstacle beside
# the task file; bad obstacles refused at their line.
source "$(dirname "$0")/lib.sh"
cd "$WORK"

for cell in post_cell shelf_cell; do
  check "$cell plans clean, with collisions [] and clearance_m" \
    bash -c '"$0" plan "$1" --json plan.json >/dev/null && python3 - <<PY
import json
d = json.load(open("plan.json"))
assert d["ok"] is True
assert d["collisions"] == [], d["collisions"]
assert d["clearance_m"] > 0.002, d["clearance_m"]
at = d["clearance_at"]
assert set(at) == {"part", "obstacle", "t_s", "stage"}, at
assert len(d["obstacles"]) >= 1 and d["obstacles"][0]["shape"] == "box", d["obstacles"]
PY' "$PICKPLACE" "$SOURCE_DIR/examples/$cell.yaml"
  check "$cell simulates without a violation" \
    bash -c '"$0" simulate "$1" >/dev/null' "$PICKPLACE" "$SOURCE_DIR/examples/$cell.yaml"
done

# The issue's post: 80 mm high at 45 degrees, the joint move above it at 50 mm swings through.
cat >post.yaml <<'YAML'
robot: seed6r
table: {z: -20}
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}
obstacles:
  - {name: post, box: [30, 30, 120], at: {xyz: [120, 120, -20]}}   # x, y, height
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0]}
    approach: 50
YAML
expect_fail "a plan through the post fails naming task, part, obstacle, depth, time and stage" \
  "task 1 \(pick cube\): [a-z0-9 ()'_]+ hits obstacle 'post' \(penetration [0-9.]+ mm\) at t = [0-9.]+ s in stage '[a-z ]+'" \
  "$PICKPLACE" plan post.yaml --no-avoid
check "its exit code is 1" bash -c '"$0" plan post.yaml --no-avoid 2>/dev/null; test $? -eq 1' \
  "$PICKPLACE"
"$PICKPLACE" plan post.yaml --no-avoid --json post.json 2>/dev/null || true
check "the failure JSON names the collisions" python3 - <<'PY'
import json
d = json.load(open("post.json"))
assert d["ok"] is False and d["error"]["kind"] == "collision", d
c = d["collisions"]
assert c and all(set(x) >= {"stage", "part", "obstacle", "t_s", "depth_m"} for x in c), c
assert any(x["obstacle"] == "post" and x["depth_m"] > 0.001 for x in c), c
# Each contact spans first_t_s .. last_t_s, its deepest point t_s inside.
assert all(x["first_t_s"] <= x["t_s"] <= x["last_t_s"] for x in c), c
PY
expect_fail "simulate reports the same contact with the same model and words" \
  "hits obstacle 'post' \(penetration [0-9.]+ mm\)" "$PICKPLACE" simulate post.yaml --no-avoid
# Routing on (the default): the same cell plans, the colliding joint move routed around the post.
check "with routing the joint move goes around the post and the plan is clean" \
  bash -c '"$0" plan post.yaml --json routed.json >/dev/null && python3 - <<PY
import json
d = json.load(open("routed.json"))
assert d["collisions"] == [], d["collisions"]
assert any("post" in s.get("routed", {}).get("around", []) for s in d["stages"]), d["stages"]
PY' "$PICKPLACE"
check "simulate of the routed cell reports no violation" \
  bash -c '"$0" simulate post.yaml >/dev/null' "$PICKPLACE"

# An STL mesh beside the task file, in the file's unit; far from the arm.
cat >jig.stl <<'STL'
solid jig
facet normal 0 0 -1
outer loop
vertex 0 0 0
vertex 0 40 0
vertex 40 0 0
endloop
endfacet
facet normal 0 -1 0
outer loop
vertex 0 0 0
vertex 40 0 0
vertex 0 0 40
endloop
endfacet
facet normal -1 0 0
outer loop
vertex 0 0 0
vertex 0 0 40
vertex 0 40 0
endloop
endfacet
facet normal 1 1 1
outer loop
vertex 40 0 0
vertex 0 40 0
vertex 0 0 40
endloop
endfacet
endsolid jig
STL
cat >mesh.yaml <<'YAML'
robot: seed6r
table: {z: -20}
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}
obstacles:
  - {name: jig, mesh: jig.stl, at: {xyz: [0, -200, -20]}}
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0]}
YAML
check "an STL obstacle plans and is in the JSON" bash -c '"$0" plan mesh.yaml --json m.json >/dev/null &&
  python3 -c "import json; o = json.load(open(\"m.json\"))[\"obstacles\"][0]; assert o[\"shape\"] == \"mesh\" and o[\"triangles\"] == 4, o"' "$PICKPLACE"
check "with --robot the STL obstacle is read as well (beside the task file)" bash -c \
  'cd / && "$0" plan "$1/mesh.yaml" --robot seed6r --json "$1/mr.json" >/dev/null &&
  python3 -c "import json; o = json.load(open(\"$1/mr.json\"))[\"obstacles\"][0]; assert o[\"triangles\"] == 4, o"' \
  "$PICKPLACE" "$PWD"
sed 's/jig.stl/missing.stl/' mesh.yaml >missing.yaml
expect_fail "a missing mesh is refused with its line and path" \
  "missing.yaml:6:[0-9]+: obstacles\[0\]\.mesh: no mesh file '.*missing.stl'" \
  "$PICKPLACE" plan missing.yaml
sed 's/mesh: jig.stl/box: [30, -1, 80]/' mesh.yaml >badbox.yaml
expect_fail "a negative size is refused at its line" \
  "badbox.yaml:6:[0-9]+: obstacles\[0\]\.box\[1\]: must be > 0, got -1" "$PICKPLACE" plan badbox.yaml
finish
