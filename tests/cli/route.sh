#!/usr/bin/env bash
# pickplace plan | simulate and routing (docs/routing.md): a joint move through a post is routed
# around it (the summary and plan --json say so, simulate finds no link in the post), --no-avoid
# keeps the straight move (plan then fails on the post, simulate sees it hit), and a goal inside the post fails
# with exit code 1 naming it.
source "$(dirname "$0")/lib.sh"
cd "$WORK"

cell() {  # cell POST_XYZ: the report's example with a post
  cat <<YAML
robot: seed6r
units: {length: mm, angle: deg}
tool: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
home: [0, 0, 0, 0, 0, 0]
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}}
  - {name: post, size: [30, 30, 80], at: {xyz: $1, rpy: [180, 0, 0]}}
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
    approach: 50
planning: {avoid_collisions: true, clearance: 2, seed: 1, time_limit: 1}
YAML
}
cell "[120, 120, 80]" >post.yaml
cell "[0, 170, 100]" >blocked.yaml

"$PICKPLACE" plan post.yaml --json plan.json >summary.txt
check "plan: the summary says which stage went around what" \
  grep -q "routed around post through" summary.txt
check "plan --json: stages[].routed {around, waypoints} on the routed stage only" python3 - <<'PY'
import json
d = json.load(open("plan.json"))
routed = [s for s in d["stages"] if "routed" in s]
assert [s["name"] for s in routed] == ["above place"], routed
assert routed[0]["routed"]["around"] == ["post"], routed
assert routed[0]["routed"]["waypoints"] >= 1, routed
PY
"$PICKPLACE" simulate post.yaml --json run.json >run.txt
check "simulate: the routed plan runs without a violation" grep -q "the run completes" run.txt

expect_fail "plan --no-avoid: the straight move fails the collision pass naming the post" \
  "'post'" "$PICKPLACE" plan post.yaml --no-avoid --json straight.json
check "plan --no-avoid --json: ok false, nothing routed" python3 -c "
import json; d = json.load(open('straight.json'))
assert d['ok'] is False and d['error']['kind'] == 'collision', d['error']
assert 'post' in d['error']['message'], d['error']"
expect_fail "simulate --no-avoid: the straight move hits the post" "post" \
  "$PICKPLACE" simulate post.yaml --no-avoid

expect_fail "a goal inside the post fails naming it" "above place.*'post'" \
  "$PICKPLACE" plan blocked.yaml
"$PICKPLACE" plan blocked.yaml >/dev/null 2>&1 && code=0 || code=$?
check "... with exit code 1 (a computation failed)" test "$code" = 1

finish
