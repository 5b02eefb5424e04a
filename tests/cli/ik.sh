#!/usr/bin/env bash
# pickplace ik: the contract of docs/inverse-kinematics.md, end to end: the report's IK checks,
# units, --all/--near/--branch, the table for people, --batch, and the failures.
source "$(dirname "$0")/lib.sh"

# The report's four IK checks: FK -> ik --json --all; one solution is q to 1e-9 rad, every
# solution reproduces the pose (checked with fk --batch).
check "the report's IK checks, through the CLI" python3 - "$PICKPLACE" <<'PY'
import json, subprocess, sys
exe = sys.argv[1]
table = [[-2.3939, -0.0103, -1.0029, 0.5358, -1.7353, 2.8887],
         [1.2946, -2.9416, -1.4016, -2.8515, -2.5313, 2.0323],
         [1.2241, -1.1492, 2.8288, -2.9252, -0.3849, -0.7442],
         [1.1230, 1.6194, 1.5276, -0.6772, 0.9769, -2.0660]]
for q in table:
    fk = json.loads(subprocess.check_output([exe, "fk", "--json"] + [repr(v) for v in q]))
    m = " ".join(repr(v) for row in fk["matrix"] for v in row)
    ik = json.loads(subprocess.check_output([exe, "ik", "--json", "--all", "--matrix", m]))
    sols = ik["solutions"]
    assert ik["solver"] == "analytic", ik
    assert len(sols) == 16, len(sols)          # 8 branches x joint 6 at q6 and q6 -+ 2 pi
    assert len({s["branch"] for s in sols}) == 8
    assert min(max(abs(a - b) for a, b in zip(s["q"], q)) for s in sols) < 1e-9, q
    batch = "\n".join(" ".join(repr(v) for v in s["q"]) for s in sols) + "\n"
    out = subprocess.run([exe, "fk", "--batch"], input=batch, capture_output=True, text=True,
                         check=True).stdout.splitlines()
    for line in out:
        mm = json.loads(line)["matrix"]
        err = max(abs(a - b) for ra, rb in zip(mm, fk["matrix"]) for a, b in zip(ra, rb))
        assert err < 1e-9, err
PY

# Units: --pose in mm and degrees equals --pose in m and rad and the same --matrix.
"$PICKPLACE" ik --json --pose 170,0,0,180,0,0 --mm --deg >"$WORK/mmdeg.json"
"$PICKPLACE" ik --json --pose 0.17,0,0,3.141592653589793,0,0 >"$WORK/si.json"
"$PICKPLACE" ik --json --matrix "1 0 0 0.17  0 -1 0 0  0 0 -1 0  0 0 0 1" >"$WORK/matrix.json"
"$PICKPLACE" ik --json --mm --matrix "1 0 0 170  0 -1 0 0  0 0 -1 0  0 0 0 1" >"$WORK/matrix_mm.json"
check "the report's pick pose is reachable; units agree" python3 - "$WORK" <<'PY'
import json, sys
w = sys.argv[1]
docs = [json.load(open(f"{w}/{n}.json")) for n in ["mmdeg", "si", "matrix", "matrix_mm"]]
assert docs[0]["solutions"], docs[0]
import math
def same(a, b):  # the same solutions, in any order: ties (-pi or +pi at the ends of a +-180 deg
    assert len(a) == len(b), (len(a), len(b))  # joint, q6 -+ 2 pi) may fall either way
    for s in a:
        assert any(s["branch"] == t["branch"] and
                   max(abs(math.remainder(x - y, 2 * math.pi)) for x, y in zip(s["q"], t["q"]))
                   < 1e-9 for t in b), s
for d in docs[1:]:
    same(d["solutions"], docs[0]["solutions"])
for s in docs[0]["solutions"]:
    assert s["within_limits"] is True
    assert set(s) >= {"q", "branch", "within_limits"}
PY

# --all lists the solutions outside the limits too (puma560 has narrow limits); --near picks.
M="$("$PICKPLACE" fk --robot puma560 --json 0.3 -0.4 0.5 0.6 0.7 0.8 | python3 -c \
  'import json,sys; print(" ".join(repr(v) for r in json.load(sys.stdin)["matrix"] for v in r))')"
"$PICKPLACE" ik --robot puma560 --json --matrix "$M" >"$WORK/in.json"
"$PICKPLACE" ik --robot puma560 --json --all --matrix "$M" --near 0.3,-0.4,0.5,0.6,0.7,0.8 >"$WORK/all.json"
"$PICKPLACE" ik --robot puma560 --json --all --matrix "$M" --near 17,-23,29,34,40,46 --deg >"$WORK/deg.json"
check "--all lists more, flags them; --near chooses the nearest within limits" python3 - "$WORK" <<'PY'
import json, sys
w = sys.argv[1]
inside = json.load(open(f"{w}/in.json"))
every = json.load(open(f"{w}/all.json"))
assert all(s["within_limits"] for s in inside["solutions"])
assert len(every["solutions"]) > len(inside["solutions"]), (len(every["solutions"]), len(inside["solutions"]))
assert any(not s["within_limits"] for s in every["solutions"])
ref = [0.3, -0.4, 0.5, 0.6, 0.7, 0.8]
chosen = every["solutions"][every["chosen"]]
assert max(abs(a - b) for a, b in zip(chosen["q"], ref)) < 1e-9, chosen
d = lambda s: sum((a - b) ** 2 for a, b in zip(s["q"], ref))
assert all(d(chosen) <= d(s) for s in every["solutions"] if s["within_limits"])
deg = json.load(open(f"{w}/deg.json"))
assert deg["solutions"][deg["chosen"]]["branch"] == chosen["branch"]
for s in every["solutions"]:
    assert set(s["singularity"]) == {"wrist", "shoulder_m", "elbow"}
PY

# --branch picks that branch; the table for people marks the chosen one.
"$PICKPLACE" ik --json --pose 0.17,0,0,3.141592653589793,0,0 --branch back/down/flip >"$WORK/branch.json"
check "--branch chooses that branch" python3 -c '
import json, sys
d = json.load(open(sys.argv[1])); assert d["solutions"][d["chosen"]]["branch"] == "back/down/flip", d' \
  "$WORK/branch.json"
"$PICKPLACE" ik --pose 170,0,0,180,0,0 --mm --deg --all >"$WORK/table.txt"
check "the table has branch labels, limit flags and the chosen mark" bash -c "
  grep -qE '^\* +[0-9]+ (front|back)/(up|down)/(noflip|flip) ' '$WORK/table.txt' &&
  grep -q 'front/up/noflip' '$WORK/table.txt' && grep -q ' ok ' '$WORK/table.txt' &&
  grep -q 'q1 \[deg\]  *q2 \[deg\]' '$WORK/table.txt' && grep -qE '^[0-9]+ solutions, [0-9]+ within the joint limits' '$WORK/table.txt'"

# ur5: no spherical wrist, the UR-class closed form: all eight branches, labelled.
M="$("$PICKPLACE" fk --robot ur5 --json 0.3 -1.2 1.4 -0.8 1.1 0.4 | python3 -c \
  'import json,sys; print(" ".join(repr(v) for r in json.load(sys.stdin)["matrix"] for v in r))')"
"$PICKPLACE" ik --robot ur5 --json --all --matrix "$M" --near 0.32,-1.18,1.43,-0.79,1.08,0.41 >"$WORK/ur5.json"
check "ur5 gets the UR closed form: eight branches, q among them" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["solver"] == "analytic" and d["ik_class"] == "ur", d
assert len({s["branch"] for s in d["solutions"]}) == 8, d
assert min(max(abs(a - b) for a, b in zip(s["q"], [0.3, -1.2, 1.4, -0.8, 1.1, 0.4]))
           for s in d["solutions"]) < 1e-9
assert d["solutions"][d["chosen"]]["within_limits"]' "$WORK/ur5.json"
"$PICKPLACE" ik --robot ur5 --json --matrix "$M" --near 0.3,-1.2,1.4,-0.8,1.1,0.4 --branch back/down/flip >"$WORK/ur5b.json"
check "ur5: --branch picks one of them" python3 -c '
import json, sys
d = json.load(open(sys.argv[1])); assert d["solutions"][d["chosen"]]["branch"] == "back/down/flip", d' \
  "$WORK/ur5b.json"

# An arm of neither class (ur5 with axis 4 tilted by 5 deg): the numeric solver answers.
sed 's/^  - {name: elbow,         d: 0,        a: -0.39225, alpha:   0,/  - {name: elbow,         d: 0,        a: -0.39225, alpha:   5,/' \
  "$SOURCE_DIR/robots/ur5.yaml" >"$WORK/tilted.yaml"
check "the tilted arm file differs from ur5" bash -c "! cmp -s '$SOURCE_DIR/robots/ur5.yaml' '$WORK/tilted.yaml'"
M="$("$PICKPLACE" fk --robot "$WORK/tilted.yaml" --json 0.3 -1.2 1.4 -0.8 1.1 0.4 | python3 -c \
  'import json,sys; print(" ".join(repr(v) for r in json.load(sys.stdin)["matrix"] for v in r))')"
"$PICKPLACE" ik --robot "$WORK/tilted.yaml" --json --matrix "$M" --near 0.32,-1.18,1.43,-0.79,1.08,0.41 >"$WORK/tilted.json"
check "an arm of neither class goes to the numeric solver" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["solver"] == "numeric" and d["ik_class"] == "numeric" and d["solutions"][0]["branch"] == "numeric", d
assert max(abs(a - b) for a, b in zip(d["solutions"][0]["q"], [0.3, -1.2, 1.4, -0.8, 1.1, 0.4])) < 1e-6
assert d["position_error_m"] < 1e-9 and d["iterations"] >= 1' "$WORK/tilted.json"
expect_fail "--branch on a numeric arm is refused" "no analytic solver" \
  "$PICKPLACE" ik --robot "$WORK/tilted.yaml" --matrix "$M" --branch front/up/noflip

# robot list: every built-in with its closed form and reach; --names the names alone.
"$PICKPLACE" robot list >"$WORK/list.txt"
check "robot list shows the library with classes and reach" bash -c "
  grep -qE '^ur5e +ur +[0-9]+\.[0-9] *$' '$WORK/list.txt' &&
  grep -qE '^kuka_kr6_r900 +opw +901\.5 *$' '$WORK/list.txt' &&
  grep -qE '^abb_irb120 +opw +580\.0 *$' '$WORK/list.txt' && grep -q 'reach\[mm\]' '$WORK/list.txt'"
check "robot list --names: one name a line" bash -c "
  test \"\$('$PICKPLACE' robot list --names | wc -l)\" -eq 11 && '$PICKPLACE' robot list --names | grep -qx staubli_tx2_60"
check "robot list --json" python3 -c '
import json, subprocess, sys
d = json.loads(subprocess.check_output([sys.argv[1], "robot", "list", "--json"]))
byname = {r["name"]: r for r in d}
assert byname["ur10e"]["ik"] == "ur" and byname["fanuc_lrmate200id"]["ik"] == "opw", d
assert abs(byname["kuka_kr6_r900"]["wrist_centre_reach_m"] - 0.9015) < 5e-4, d' "$PICKPLACE"

# Failures: unreachable exits 1 and says by how much; bad input exits 2.
set +e
"$PICKPLACE" ik --pose 1,0,0,0,0,0 >/dev/null 2>"$WORK/err"; status=$?
set -e
check "an unreachable pose exits 1" test "$status" -eq 1
check "... and says it is out of reach by how many mm" grep -qE "out of reach by [0-9]+\.[0-9]+ mm" "$WORK/err"
expect_fail "NaN is refused" "not finite" "$PICKPLACE" ik --matrix "1 0 0 nan 0 1 0 0 0 0 1 0 0 0 0 1"
expect_fail "a rotation that is not orthonormal is refused" "not orthonormal" \
  "$PICKPLACE" ik --matrix "1 0.1 0 0.1 0 1 0 0 0 0 1 0.2 0 0 0 1"
expect_fail "a last row other than 0 0 0 1 is refused" "last row must be 0 0 0 1" \
  "$PICKPLACE" ik --matrix "1 0 0 0.1 0 1 0 0 0 0 1 0.2 0 0 1 1"
expect_fail "15 numbers are refused" "expected 16 numbers, got 15" \
  "$PICKPLACE" ik --matrix "1 0 0 0.1 0 1 0 0 0 0 1 0.2 0 0 0"
expect_fail "--matrix and --pose together are refused" "excludes" \
  "$PICKPLACE" ik --matrix "1 0 0 0.1 0 1 0 0 0 0 1 0.2 0 0 0 1" --pose 0,0,0,0,0,0
expect_fail "no pose at all is refused" "give the TCP pose" "$PICKPLACE" ik
expect_fail "a bad branch name is refused" "unknown branch" \
  "$PICKPLACE" ik --pose 0.17,0,0,3.14159,0,0 --branch left/up/noflip
expect_fail "--near needs six numbers" "expected 6 numbers" \
  "$PICKPLACE" ik --pose 0.17,0,0,3.14159,0,0 --near 1,2,3

# --batch: good, unreachable, malformed, NaN and non-orthonormal lines; the run goes on.
{
  echo "1 0 0 0.17  0 -1 0 0  0 0 -1 0  0 0 0 1"
  echo "1 0 0 2.0  0 1 0 0  0 0 1 0  0 0 0 1"
  echo "these are not numbers"
  echo "1 0 0 nan  0 1 0 0  0 0 1 0  0 0 0 1"
  echo ""
  echo "2 0 0 0.1  0 1 0 0  0 0 1 0  0 0 0 1"
  echo "1 0 0 0  0 -1 0 0.17  0 0 -1 0  0 0 0 1"
} >"$WORK/batch.txt"
set +e
"$PICKPLACE" ik --batch <"$WORK/batch.txt" >"$WORK/batch.jsonl"; status=$?
set -e
check "ik --batch exits non-zero after bad lines" test "$status" -ne 0
check "ik --batch: one object per pose line, errors in place" python3 - "$WORK/batch.jsonl" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
assert len(lines) == 6, lines
good, far, bad, nan, scaled, place = lines
assert good["solutions"] and good["line"] == 1 and "error" not in good
assert far["solutions"] == [] and "out of reach" in far["error"] and far["out_of_reach_by_m"] > 1
assert "error" in bad and bad["line"] == 3 and "solutions" not in bad
assert "not finite" in nan["error"] and nan["line"] == 4
assert "not orthonormal" in scaled["error"] and scaled["line"] == 6
assert place["solutions"] and place["line"] == 7
PY

finish
