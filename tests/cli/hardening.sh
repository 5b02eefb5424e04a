#!/usr/bin/env bash
# Issue 18, the CLI: every input answered with one convention. Usage errors exit 2 with the
# usage line; text that is not UTF-8 is refused where it is read (batches go on); absurd poses
# and inputs past the documented caps get a sentence, never an abort; no output is touched by a
# command that fails; flags are in the units the command is in; fk warns outside the limits;
# fk --batch pipes into ik --batch; plan and traj CSV share one layout.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
P=$PICKPLACE

# --- exit codes: usage errors are 2 with the usage line, never CLI11's 106/109 ---
expect_code "no subcommand" 2 "usage: pickplace" "$P"
expect_code "plan --robot without a value" 2 "usage: pickplace plan" "$P" plan --robot
expect_code "fk with an unknown flag" 2 "usage: pickplace fk" "$P" fk --nosuch 0 0 0 0 0 0
expect_code "traj ptp without --profile" 2 "usage: pickplace traj ptp" \
  "$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0
expect_code "ik --matrix and --pose together" 2 "usage: pickplace ik" \
  "$P" ik --pose 0.17,0,0,3.14,0,0 --matrix "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"
expect_code "plan --dt outside the one range" 2 "usage: pickplace plan" "$P" plan --dt 0.00005
check "--help still exits 0" bash -c '"$0" plan --help >/dev/null' "$P"

# --- text that is not UTF-8 ---
python3 - <<'PY'
good = "0 0 0 0 0 0\n"
with open("joints.txt", "wb") as f:
    f.write(good.encode() * 3 + b"0 0 \xff\xfe 0 0 0\n" + good.encode() * 3)
with open("bad_name.yaml", "wb") as f:
    f.write(b"robot: seed6r\nunits: {length: mm, angle: deg}\nobjects:\n"
            b"  - name: cu\xffbe\n    size: [20, 20, 20]\n    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}\n")
PY
set +e; "$P" fk --batch <joints.txt >fk_batch.jsonl; status=$?; set -e
check "fk --batch: a line that is not UTF-8 answers an error, exit 2, the batch goes on" \
  python3 - "$status" <<'PY'
import json, sys
assert sys.argv[1] == "2", sys.argv[1]
lines = [json.loads(l) for l in open("fk_batch.jsonl")]
assert len(lines) == 7, len(lines)
assert lines[3]["line"] == 4 and "not UTF-8" in lines[3]["error"] and "column 5" in lines[3]["error"]
assert all("matrix" in l for i, l in enumerate(lines) if i != 3)
PY
expect_code "plan: a task file that is not UTF-8 is refused at its line and column" 2 \
  "bad_name.yaml:4:13: .*not UTF-8" "$P" plan bad_name.yaml --json bad.json
check "plan --json gets the error as JSON" python3 -c '
import json; d = json.load(open("bad.json")); assert d["ok"] is False and d["error"]["location"]["line"] == 4'
set +e; printf '1 0 0 \xff\n' | "$P" ik --batch >"$WORK/out"; status=$?; set -e
check "ik --batch: a line that is not UTF-8 exits 2" test "$status" = 2
grep -q '"error":"line 1, column 7: not UTF-8' "$WORK/out" && echo "ok: ik --batch error line" ||
  { echo "FAIL: ik --batch error line: $(cat "$WORK/out")"; failures=$((failures + 1)); }

# --- messages: at most ~80 characters of the input, control bytes escaped ---
python3 -c 'print("robot: seed6r\nhome: [0, 0, 0, 0, 0, " + "7" * 200000 + "x]")' >long.yaml
expect_code "a long bad value is quoted short" 2 "\.\.\. \(200001 bytes in all\)" "$P" plan long.yaml
check "the message stays short" test "$(wc -c <"$WORK/err")" -lt 400
expect_code "control bytes in a flag are escaped" 2 '\\x1B\[31m' "$P" fk $'\e[31m' 0 0 0 0 0
check "no raw escape byte on stderr" bash -c '! grep -q $'"'"'\x1b'"'"' "$0"' "$WORK/err"
expect_code "plan of a directory says it is one" 2 "is a directory" "$P" plan /tmp

# --- IK says no to the impossible ---
for robot in puma560 seed6r ur5; do
  expect_code "ik --robot $robot --pose 1e308,...: refused" 2 "more than 1e\+06 m from the origin" \
    "$P" ik --robot $robot --pose 1e308,0,0,0,0,0
done
expect_code "ik --pose nan: refused" 2 "not finite" "$P" ik --pose nan,0,0,0,0,0
cat >far_tool.yaml <<'YAML'
robot: seed6r
units: {length: mm, angle: deg}
tool: {xyz: [0, 0, 1e308], rpy: [0, 0, 0]}
objects:
  - name: cube
    size: [20, 20, 20]
    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
YAML
check "plan with a tool at 1e308 m does not succeed" bash -c '! "$0" plan far_tool.yaml >/dev/null 2>&1' "$P"

# --- caps on time and memory: a sentence naming the field, never an abort ---
cube='robot: seed6r
units: {length: mm, angle: deg}
objects:
  - name: cube
    size: [20, 20, 20]
    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}'
printf '%s\nprogram:\n  - wait: 1e5\n' "$cube" >wait.yaml
expect_code "wait: 1e5" 2 "program\[0\]\.wait: must be at most 3600 s" "$P" plan wait.yaml
printf '%s\nmotion: {gripper: {open: 1e308}}\n' "$cube" >gripper.yaml
expect_code "gripper: {open: 1e308}" 2 "motion\.gripper\.open: must be at most 60 s" "$P" plan gripper.yaml
printf '%s\n    pattern: {rows: 1000, columns: 1000, layers: 1000, pitch: [1, 1, 1]}\n' "$cube" >pattern.yaml
expect_code "a 1000 x 1000 x 1000 pattern" 2 "objects\[0\]\.pattern: .*more than the 1000" "$P" plan pattern.yaml
printf '%s\nmotion: {dt: 0.0001}\nprogram:\n  - wait: 3600\n  - wait: 3600\n  - wait: 3600\n' "$cube" >long_cycle.yaml
expect_code "a plan of too many samples" 1 "motion\.dt|more than the cap" "$P" plan long_cycle.yaml
lin=(traj lin --mm --deg --from-pose 170,0,50,180,0,0 --to-pose 170,0,0,180,0,0)
expect_code "traj lin --speed 1e-6 (mm/s)" 1 "--speed: .*more than the 1000 s" "$P" "${lin[@]}" --speed 1e-6
expect_code "traj lin --dt 1e-7" 2 "--dt: the sampling period must lie in \[0.0001, 0.1\] s" \
  "$P" "${lin[@]}" --dt 1e-7 --csv out.csv

# --- outputs are not clobbered by a command that fails ---
echo keep >keep.csv
expect_code "plan --csv keep.csv --json /nonexistent/x.json" 2 "/nonexistent/x.json" \
  "$P" plan --csv keep.csv --json /nonexistent/x.json
check "keep.csv is untouched by plan" test "$(cat keep.csv)" = keep
expect_code "traj ptp --csv keep.csv --json /nonexistent/x.json" 2 "/nonexistent/x.json" \
  "$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile cubic --csv keep.csv --json /nonexistent/x.json
check "keep.csv is untouched by traj" test "$(cat keep.csv)" = keep

# --- units: with --mm/--deg every length/angle flag is in those units, rates included ---
"$P" "${lin[@]}" --speed 100 --acceleration 1000 >lin_mm.txt
"$P" traj lin --from-pose 0.17,0,0.05,3.141592653589793,0,0 --to-pose 0.17,0,0,3.141592653589793,0,0 \
  --speed 0.1 --acceleration 1 >lin_m.txt
check "traj lin --mm --speed 100 is 100 mm/s (the same line as 0.1 m/s)" python3 - <<'PY'
import re
mm, m = open("lin_mm.txt").read(), open("lin_m.txt").read()
d = lambda t: float(re.search(r"duration ([0-9.]+) s", t).group(1))
assert abs(d(mm) - d(m)) < 1e-9, (mm, m)
assert "100 mm/s, 1000 mm/s^2" in mm, mm
assert d(mm) > 0.5, mm  # 50 mm at 100 mm/s
PY
"$P" traj lin --mm --deg --from-pose 170,0,50,180,0,0 --to-pose 170,0,0,180,0,90 \
  --rotation-speed 10 >lin_rot.txt
check "traj lin --deg --rotation-speed 10 is 10 deg/s" bash -c 'grep -q "10 deg/s" lin_rot.txt &&
  python3 -c "import re; t = open(\"lin_rot.txt\").read(); assert float(re.search(r\"duration ([0-9.]+)\", t).group(1)) >= 9"'
"$P" fk --mm --json 0 0 0 0 0 0 >fk_mm.json
"$P" fk --json 0 0 0 0 0 0 >fk_m.json
check "fk --mm: lengths of --json in mm" python3 - <<'PY'
import json
mm, m = json.load(open("fk_mm.json")), json.load(open("fk_m.json"))
assert mm["length_unit"] == "mm" and m["length_unit"] == "m"
assert all(abs(a - 1000 * b) < 1e-9 for a, b in zip(mm["position"], m["position"]))
assert abs(mm["matrix"][2][3] - 1000 * m["matrix"][2][3]) < 1e-9
PY

# --- ranges agree; fk outside the limits warns ---
printf '%s\nmotion: {dt: 0.00005}\n' "$cube" >dt.yaml
expect_code "motion.dt outside the range: the same range" 2 "\[0.0001, 0.1\] s" "$P" plan dt.yaml
"$P" fk --deg 0 200 0 0 0 0 >/dev/null 2>fk_err.txt
check "fk --deg 0 200 ... warns that joint 2 is outside its limits" grep -q "warning: joint 2 .*outside its limits" fk_err.txt
"$P" fk --deg --json 0 200 0 0 0 0 >fk_out.json 2>/dev/null
check "fk --json says so" python3 -c '
import json; d = json.load(open("fk_out.json")); assert d["within_limits"] is False and "joint 2" in d["warnings"][0]'

# --- pipes: fk --batch | ik --batch ---
printf '0.3 -0.5 0.5 0.66 -0.9 1.5\n1 -0.5 0.5 0.66 -0.9 1.5\n0 0 0 0 0 0 0\n' >q.txt
set +e; "$P" fk --batch <q.txt | "$P" ik --batch --all >ik_pipe.jsonl; set -e
"$P" fk --batch --mm <q.txt | "$P" ik --batch --all >ik_pipe_mm.jsonl || true
check "ik --batch reads fk --batch's JSON lines (m and mm)" python3 - <<'PY'
import json
for name in ["ik_pipe.jsonl", "ik_pipe_mm.jsonl"]:
    lines = [json.loads(l) for l in open(name)]
    assert len(lines) == 3, (name, lines)
    for want, l in zip([0.3, 1.0], lines[:2]):
        assert l["chosen"] is not None, (name, l)
        assert any(abs(s["q"][0] - want) < 1e-9 for s in l["solutions"]), (name, l)
    assert "the input line is an error" in lines[2]["error"], lines[2]
PY

# --- one CSV layout for plan and traj ---
"$P" plan --csv plan.csv >/dev/null
"$P" traj ptp --from 0,0,0,0,0,0 --to 1,0,0,0,0,0 --profile cubic --csv traj.csv
check "plan --csv and traj --csv share one header" bash -c '[ "$(head -1 plan.csv)" = "$(head -1 traj.csv)" ] &&
  head -1 plan.csv | grep -q ",tcp_qw,tcp_qx,tcp_qy,tcp_qz,gripper,stage$"'

# --- tables: ik --all columns align and say their units ---
"$P" ik --mm --deg --pose 170,0,0,180,0,0 --all >ik_table.txt
check "ik --all: every number stands apart, the singularity columns say their units" python3 - <<'PY'
import re
text = open("ik_table.txt").read()
header = next(l for l in text.splitlines() if "branch" in l and "q1" in l)
assert "shoulder [mm]" in header and "wrist |sin|" in header and "elbow |sin|" in header, header
rows = [l for l in text.splitlines() if re.match(r"^[ *] +\d+ ", l)]
assert len(rows) >= 8, text
assert not any(re.search(r"\d-\d", r) for r in rows), text
# q1's column ends at the same place in every row
ends = {len(r.split("  ok")[0].split("  OUTSIDE")[0]) for r in rows}
assert len(ends) == 1, ends
PY

# --- plan report: near-singular path and a unit slip ---
"$P" plan --json report.json >plan.txt
check "the default cycle warns that it comes near a singularity" bash -c 'grep -q "warning: .*stage .*near a singularity.*joint [1-6]" plan.txt'
check "plan --json carries the warning" python3 -c '
import json; d = json.load(open("report.json")); assert any("near a singularity" in w for w in d["warnings"]), d["warnings"]'
printf '%s\nmotion: {dt: 0.01, linear: {speed: 0.1}}\ntasks:\n  - pick: cube\n    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}\n    approach: 5\n' "$cube" >slip.yaml
"$P" plan slip.yaml >slip.txt
check "a unit slip in linear.speed is warned about" grep -q "warning: .*implausibly slow" slip.txt

finish
