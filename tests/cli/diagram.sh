#!/usr/bin/env bash
# pickplace diagram: every view writes a well-formed SVG with all frames, the options parse
# as documented, and a failing run leaves an existing output file alone.
source "$(dirname "$0")/lib.sh"

for view in iso front side top; do
  check "diagram --view $view writes an SVG" "$PICKPLACE" diagram --view "$view" -o "$WORK/$view.svg"
  check "$view: every DH frame and the TCP are drawn" python3 - "$WORK/$view.svg" <<'PY'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()   # raises on malformed XML
ns = {"s": "http://www.w3.org/2000/svg"}
ids = {g.get("id") for g in root.iter("{http://www.w3.org/2000/svg}g")}
for k in list(range(7)) + ["tcp"]:
    assert f"frame-{k}" in ids, k
for j in range(1, 7):
    assert f"joint-{j}" in ids, j
texts = "".join(t.text or "" for t in root.iter("{http://www.w3.org/2000/svg}text"))
for label in ["{0}", "{3}", "TCP", "DH parameters", "lengths in mm"]:
    assert label in texts, label
PY
done

# Radians and --deg give the same drawing; no --q is the home pose.
"$PICKPLACE" diagram --q 0,90,0,-45,30,0 --deg -o "$WORK/deg.svg"
"$PICKPLACE" diagram --q 0,1.5707963267948966,0,-0.7853981633974483,0.5235987755982988,0 -o "$WORK/rad.svg"
check "--deg and radians draw the same" cmp -s "$WORK/deg.svg" "$WORK/rad.svg"
"$PICKPLACE" diagram --q 0,0,0,0,0,0 -o "$WORK/zero.svg"
"$PICKPLACE" diagram -o "$WORK/home.svg"
check "no --q draws the home pose" cmp -s "$WORK/zero.svg" "$WORK/home.svg"
check "the TCP position in the inset is FK's" grep -q "x 20   y 0   z 340  mm" "$WORK/home.svg"
check "-o - writes the SVG to stdout" bash -c '"$PICKPLACE" diagram -o - | head -1 | grep -q "^<?xml"'
check "another robot, standard DH" bash -c \
  '"$PICKPLACE" diagram --robot puma560 --view front -o - | grep -q "DH parameters (standard)"'
check "a robot file" bash -c \
  '"$PICKPLACE" diagram --robot "$SOURCE_DIR/robots/ur5.yaml" -o - | grep -q "ur5"'

# Errors: exit code 2, a message, and the existing file untouched.
echo "keep me" >"$WORK/keep.svg"
expect_fail "an unknown view is rejected" "view 'back' is not iso, front, side or top" \
  "$PICKPLACE" diagram --view back -o "$WORK/keep.svg"
expect_fail "five joint values are rejected" "expected 6 numbers, got 5" \
  "$PICKPLACE" diagram --q 0,0,0,0,0 -o "$WORK/keep.svg"
set +e
"$PICKPLACE" diagram --q 1,2,x,4,5,6 -o "$WORK/keep.svg" 2>/dev/null
status=$?
set -e
check "bad input exits with 2" test "$status" -eq 2
check "a failed run leaves the existing file alone" grep -qx "keep me" "$WORK/keep.svg"
expect_fail "-o is required" "output" "$PICKPLACE" diagram --view top
expect_fail "an unwritable path fails" "." "$PICKPLACE" diagram -o "$WORK/no/such/dir/x.svg"
finish
