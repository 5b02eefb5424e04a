#!/usr/bin/env bash
# Zones end to end (issue 13): `zone:` in a task file, plan --json stages with zone_m and
# overlapping blends, the text report, the cycle shorter than the stopped one, and zone errors at
# file:line:column with exit code 2.
source "$(dirname "$0")/lib.sh"
cd "$WORK"

"$PICKPLACE" plan "$SOURCE_DIR/examples/pick_place.yaml" --json stopped.json >/dev/null
"$PICKPLACE" plan "$SOURCE_DIR/examples/pick_place_zones.yaml" --json zones.json >summary.txt
check "plan --json: zone_m on every stage, blends overlap the next stage" python3 - <<'PY'
import json
stopped = json.load(open("stopped.json"))
zones = json.load(open("zones.json"))
assert all(s["zone_m"] == 0 and s["blend"] is None for s in stopped["stages"])
names = [s["name"] for s in zones["stages"] if s["blend"] is not None]
assert names == ["above pick", "depart pick", "above place", "depart place"], names
for a, b in zip(zones["stages"], zones["stages"][1:]):
    if a["blend"] is None:
        assert a["zone_m"] == 0 and abs(a["end_s"] - b["start_s"]) < 1e-12, a
        continue
    assert abs(a["zone_m"] - 0.010) < 1e-15, a
    blend = a["blend"]
    assert abs(blend["start_s"] - b["start_s"]) < 1e-12 and abs(blend["end_s"] - a["end_s"]) < 1e-12
    assert a["start_s"] < b["start_s"] < a["end_s"] < b["end_s"], (a, b)
    assert 0 < blend["reach_m"] <= 0.010, blend
assert zones["stages"][-1]["zone_m"] == 0 and zones["stages"][-1]["blend"] is None
assert abs(zones["stages"][-1]["end_s"] - zones["cycle_time_s"]) < 1e-12
assert zones["cycle_time_s"] < stopped["cycle_time_s"], (zones["cycle_time_s"], stopped["cycle_time_s"])
assert not [w for w in zones["warnings"] if "zone" in w], zones["warnings"]  # none shrunk
PY
check "the text report shows the zones" grep -q "zone 10.0 mm: blended into the next stage" summary.txt

"$PICKPLACE" export "$SOURCE_DIR/examples/pick_place_zones.yaml" --format urscript -o cell.script
check "URScript gets the blend radius r= on the four blended moves" \
  test "$(grep -cE ', r=0\.010*\)$' cell.script)" -eq 4

cp "$SOURCE_DIR/examples/pick_place.yaml" bad.yaml
printf '  zone: -5\n' >>bad.yaml
expect_fail "a negative zone: file:line:column and the reason" \
  "bad.yaml:20:[0-9]+: motion.zone: expected a zone radius >= 0 .*got -5" \
  "$PICKPLACE" plan bad.yaml
set +e
"$PICKPLACE" plan bad.yaml --json bad.json >/dev/null 2>&1
code=$?
set -e
check "a bad zone exits 2" test "$code" -eq 2
check "--json says where" python3 -c '
import json; e = json.load(open("bad.json"))["error"]
assert e["kind"] == "bad_input" and e["location"]["field"] == "motion.zone", e
assert e["location"]["line"] == 20, e'
finish
