#!/usr/bin/env bash
# pickplace plan | simulate | new: the contract of issue 5 and docs/task-file.md, end to end:
# the default program, --json/--csv keys and columns, the simulation's final poses, the
# examples, errors with file:line:col, exit codes, and atomic outputs.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
quiet() { "$@" >/dev/null; }

# The default program: the report's example, summary for people.
"$PICKPLACE" plan >summary.txt
check "plan prints the stages and the cycle time" python3 - <<'PY'
text = open("summary.txt").read()
for word in ["above pick", "approach pick", "grip", "depart pick", "above place",
             "approach place", "release", "depart place", "home", "cycle time:",
             "peak joint speed", "lowest manipulability"]:
    assert word in text, (word, text)
PY

check "plan says which limit binds each move" python3 - <<'PY'
lines = open("summary.txt").read().splitlines()
stage = [i for i, l in enumerate(lines) if "above pick " in l and "ptp" in l][0]
assert lines[stage + 1].strip().startswith("limited by j3 acceleration"), lines[stage + 1]
line = [i for i, l in enumerate(lines) if "approach pick" in l][0]
assert lines[line + 1].strip().startswith("limited by TCP speed 0.4"), lines[line + 1]
PY

"$PICKPLACE" plan --json plan.json --csv plan.csv >/dev/null
check "plan --json: limited_by spans on every move, within the stage" python3 - <<'PY'
import json
d = json.load(open("plan.json"))
for s in d["stages"]:
    if s["kind"] not in ("ptp", "lin"):
        assert "limited_by" not in s, s
        continue
    assert s["limited_by"], s["name"]
    for span in s["limited_by"]:
        assert s["start_s"] <= span["from_s"] <= span["to_s"] <= s["end_s"], (s["name"], span)
        assert span["limit"] in ("TCP speed",) or span["limit"].split()[1] in (
            "velocity", "acceleration", "jerk"), span
PY
check "plan --json: cycle_time_s and stages {name, kind, start_s, end_s}" python3 - <<'PY'
import json
d = json.load(open("plan.json"))
assert d["cycle_time_s"] > 0
kinds = [s["kind"] for s in d["stages"]]
assert kinds == ["ptp", "lin", "grip", "lin", "ptp", "lin", "release", "lin", "ptp"], kinds
for a, b in zip(d["stages"], d["stages"][1:]):
    assert set(a) >= {"name", "kind", "start_s", "end_s"}
    assert abs(a["end_s"] - b["start_s"]) < 1e-12 and a["start_s"] <= a["end_s"]
assert abs(d["stages"][-1]["end_s"] - d["cycle_time_s"]) < 1e-12
assert len(d["peak_speed_fraction"]) == 6 and max(d["peak_speed_fraction"]) <= 1 + 1e-9
assert d["min_manipulability"] > 0
PY
check "plan --csv: the trajectory columns, then the TCP pose, the gripper and the stage" python3 - <<'PY'
import csv, json
rows = list(csv.reader(open("plan.csv")))
head = rows[0]
q = lambda p: [f"{p}{i}" for i in range(1, 7)]
# Issue 18: one layout with traj --csv (docs/cli.md); the gripper moved from column 22 to 26.
tcp = ["tcp_x", "tcp_y", "tcp_z", "tcp_qw", "tcp_qx", "tcp_qy", "tcp_qz"]
assert head == ["t"] + q("q") + q("qd") + q("qdd") + tcp + ["gripper", "stage"], head
data = [[float(x) for x in r] for r in rows[1:]]
d = json.load(open("plan.json"))
assert len(data) == d["sample_count"]
t = [r[0] for r in data]
assert t[0] == 0 and all(b > a for a, b in zip(t, t[1:]))
assert abs(t[-1] - d["cycle_time_s"]) < 1e-12
# Every stage boundary is a sample; the TCP is at the pick at the end of "approach pick".
for s in d["stages"]:
    assert min(abs(x - s["end_s"]) for x in t) < 1e-12
pick_end = d["stages"][1]["end_s"]
row = min(data, key=lambda r: abs(r[0] - pick_end))
assert max(abs(a - b) for a, b in zip(row[19:22], [0.17, 0, 0])) < 1e-9, row[19:22]
assert {r[26] for r in data} >= {0.0, 1.0} and all(0 <= r[26] <= 1 for r in data)
assert [int(r[27]) for r in data] == sorted(int(r[27]) for r in data)  # stages in order
assert int(data[0][27]) == 0 and int(data[-1][27]) == len(d["stages"]) - 1
PY

"$PICKPLACE" simulate --json run.json >sim.txt
check "simulate --json: the cube ends at the place pose, events logged" python3 - <<'PY'
import json
d = json.load(open("run.json"))
cube = d["objects"][0]
assert cube["name"] == "cube"
m = cube["final_pose"]["matrix"]
want = [[1, 0, 0, 0], [0, -1, 0, 0.17], [0, 0, -1, 0], [0, 0, 0, 1]]
assert max(abs(a - b) for ra, rb in zip(m, want) for a, b in zip(ra, rb)) < 1e-9, m
events = [e["event"] for e in d["events"]]
assert "attach" in events and "release" in events, events
assert d["ok"] is True and d["violations"] == []
assert cube["resting_on"] == "table"
PY

# Every example plans and simulates cleanly.
for example in "$SOURCE_DIR"/examples/*.yaml; do
  check "example $(basename "$example") plans and simulates" \
    quiet "$PICKPLACE" simulate "$example" --json "$(basename "$example").run.json"
done
check "the pallet example puts the four boxes on the pallet" python3 - <<'PY'
import json
d = json.load(open("pallet.yaml.run.json"))
assert sorted(o["name"] for o in d["objects"]) == ["box1", "box2", "box3", "box4"]
assert all(o["resting_on"] == "table" for o in d["objects"]), d["objects"]
assert d["warnings"] == 0
PY

# pickplace new: a commented task that plans; never overwrites without --force.
"$PICKPLACE" new cell.yaml >/dev/null
check "new writes a commented task file that plans" quiet "$PICKPLACE" plan cell.yaml
check "the new file is commented" grep -q "^# A pickplace task file" cell.yaml
echo "mine" >keep.yaml
expect_fail "new refuses to overwrite" "exists already" "$PICKPLACE" new keep.yaml
check "the refused file is untouched" grep -qx "mine" keep.yaml
check "new --force replaces it" quiet "$PICKPLACE" new keep.yaml --force

# Errors: the file, line, column and key; exit 2 for bad input, 1 for a failed plan or run.
cat >bad.yaml <<'EOF'
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}
tasks:
  - pick: cube
    plaec: {xyz: [0, 170, 0]}
EOF
expect_fail "an unknown key names file:line:col and suggests" \
  "bad.yaml:5:5: tasks\[0\].plaec: unknown key 'plaec' \(did you mean 'place'\?\)" \
  "$PICKPLACE" plan bad.yaml
"$PICKPLACE" plan bad.yaml >/dev/null 2>&1 && rc=0 || rc=$?
check "bad input exits 2" test "$rc" = 2
cat >far.yaml <<'EOF'
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [600, 0, 0]}}
tasks:
  - {pick: cube, place: {xyz: [0, 170, 0]}}
EOF
expect_fail "an unreachable pick names the task, the stage and the distance" \
  "task 1 \(pick cube\), stage 'above pick': the approach point above the pick is out of reach by [0-9.]+ mm" \
  "$PICKPLACE" plan far.yaml
"$PICKPLACE" plan far.yaml >/dev/null 2>&1 && rc=0 || rc=$?
check "a failed plan exits 1" test "$rc" = 1
cat >nothing.yaml <<'EOF'
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}
program:
  - movej: {xyz: [150, 50, 30]}
  - grip
  - movej: home
EOF
expect_fail "a grip with nothing there fails the run" "the gripper closes on nothing" \
  "$PICKPLACE" simulate nothing.yaml --json nothing.json
check "the failed run still writes its JSON, ok false" python3 -c '
import json; d = json.load(open("nothing.json")); assert d["ok"] is False and d["violations"]'

# A task that cannot be planned or read: --json gets {"ok": false, "error": {kind, message,
# location}} for scripts (the exit code still from the kind); the CSV is left as it was.
echo "OLD" >out.json
echo "OLD" >out.csv
"$PICKPLACE" plan far.yaml --json out.json --csv out.csv >/dev/null 2>err.txt && rc=0 || rc=$?
check "an unplannable task still exits 1" test "$rc" = 1
check "failed plans leave an existing CSV untouched" test "$(cat out.csv)" = OLD
check "plan --json of an unreachable task: the error's kind, sentence and stage" python3 - <<'PY'
import json
d = json.load(open("out.json"))
assert d["ok"] is False and set(d) == {"ok", "error"}, d
e = d["error"]
assert e["kind"] == "unreachable", e
assert e["message"] == open("err.txt").read().removeprefix("pickplace: ").rstrip("\n"), e
assert e["message"].startswith("task 1 (pick cube), stage 'above pick': "), e
loc = e["location"]
assert loc["task"] == 0 and loc["stage"] == 0 and loc["stage_name"] == "above pick", loc
assert "line" not in loc and "step" not in loc, loc
PY
"$PICKPLACE" plan bad.yaml --json out.json --csv out.csv >/dev/null 2>&1 && rc=0 || rc=$?
check "an unreadable task still exits 2" test "$rc" = 2
check "a bad task leaves the CSV untouched too" test "$(cat out.csv)" = OLD
check "plan --json of a bad task file: bad_input at its file, line, column and field" python3 - <<'PY'
import json
e = json.load(open("out.json"))["error"]
assert e["kind"] == "bad_input", e
assert e["location"] == {"file": "bad.yaml", "line": 5, "column": 5, "field": "tasks[0].plaec"}, e
assert e["message"].startswith("bad.yaml:5:5: tasks[0].plaec: unknown key 'plaec'"), e
PY
"$PICKPLACE" simulate far.yaml --json run_far.json >/dev/null 2>&1 && rc=0 || rc=$?
check "simulate --json of an unplannable task: exit 1, ok false and the error" python3 -c "
import json; d = json.load(open('run_far.json')); assert $rc == 1 and d['ok'] is False, d
assert d['error']['kind'] == 'unreachable' and d['error']['location']['stage_name'] == 'above pick', d"
"$PICKPLACE" plan far.yaml --json - 2>/dev/null >stdout.json || true
check "plan --json - writes the error answer to stdout" python3 -c "
import json; assert json.load(open('stdout.json'))['error']['kind'] == 'unreachable'"
"$PICKPLACE" plan --json out.json --csv out.csv >/dev/null
check "a good plan replaces them completely, ok true" python3 -c '
import json; assert json.load(open("out.json"))["ok"] is True
assert open("out.csv").readline().startswith("t,q1")'
check "no temporary files are left behind" test "$(ls -A | grep -c -v -E '\.(json|csv|yaml|txt)$|^(out|err)$')" = 0
mkdir -p ro && chmod 555 ro
if [ "$(id -u)" != 0 ]; then
  expect_fail "an unwritable output is an error" "ro/" "$PICKPLACE" plan --json ro/plan.json
  expect_fail "an unwritable error answer still prints the plan's error" "out of reach" \
    "$PICKPLACE" plan far.yaml --json ro/plan.json
fi

# Files that hold no task: an empty file at its first line, a folder said to be one.
: >empty.yaml
expect_fail "an empty task file names its first line" "empty.yaml:1:1: the task file is empty" \
  "$PICKPLACE" plan empty.yaml
mkdir -p folder.yaml
expect_fail "a folder is not a task file" "folder.yaml: is a directory, not a file" \
  "$PICKPLACE" plan folder.yaml
"$PICKPLACE" plan folder.yaml --json folder.json >/dev/null 2>&1 && rc=0 || rc=$?
check "a folder exits 2 with an io error in --json" python3 -c "
import json; e = json.load(open('folder.json'))['error']; assert $rc == 2, $rc
assert e['kind'] == 'io' and e['location'] == {'file': 'folder.yaml'}, e"

# JSON on stdout keeps the summary off it.
"$PICKPLACE" plan --json - 2>/dev/null | python3 -c 'import json, sys; json.load(sys.stdin)'
check "--json - writes only JSON to stdout" test $? = 0

finish
