#!/usr/bin/env bash
# Regenerates every figure under docs/figures from the library's own output: the kinematic
# diagrams (pickplace diagram), the profile and move plots (pickplace traj ... --csv) and the
# pick-and-place cycle (pickplace plan --csv --json), plotted with gnuplot.
# Usage: scripts/make_docs.sh   (PICKPLACE=path/to/pickplace overrides build/bin/pickplace)
set -euo pipefail
cd "$(dirname "$0")/.."
PICKPLACE=${PICKPLACE:-build/bin/pickplace}
[ -x "$PICKPLACE" ] || { echo "make_docs: $PICKPLACE not found (build first, or set PICKPLACE)" >&2; exit 1; }
command -v gnuplot >/dev/null || { echo "make_docs: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 1; }
FIG=docs/figures
DATA=$(mktemp -d)
trap 'rm -rf "$DATA"' EXIT
mkdir -p "$FIG"

# --- Kinematic structure diagrams -------------------------------------------------------
"$PICKPLACE" diagram --view front -o "$FIG/seed6r-home-front.svg"
"$PICKPLACE" diagram --view iso -o "$FIG/seed6r-home-iso.svg"
"$PICKPLACE" diagram --view side -o "$FIG/seed6r-home-side.svg"
"$PICKPLACE" diagram --view iso --q 1,-0.5,0.5,0.66,-0.9,1.5 \
  --title "seed6r at the report's FK check 2, q = (1, -0.5, 0.5, 0.66, -0.9, 1.5) rad" \
  -o "$FIG/seed6r-check2-iso.svg"
"$PICKPLACE" diagram --robot docs/figures/seed6r-standard.yaml --view side \
  --title "seed6r in standard DH (docs/figures/seed6r-standard.yaml)" -o "$FIG/seed6r-standard-side.svg"
"$PICKPLACE" diagram --robot puma560 --view iso --q 0,45,-30,20,40,0 --deg -o "$FIG/puma560-iso.svg"

GP_TERM="set terminal svg size 900,620 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'"
GP_STYLE="set grid lc rgb '#dddddd'; set key top left box opaque; set datafile separator ','"

# --- 1-D profiles: joint 2 from 0 to 1 rad in 2 s, each profile ---------------------------
for p in cubic quintic lspb scurve; do
  "$PICKPLACE" traj ptp --from 0,0,0,0,0,0 --to 0,1,0,0,0,0 --profile "$p" --duration 2 \
    --dt 0.005 --csv "$DATA/$p.csv" 2>/dev/null
done
gnuplot <<GP
$GP_TERM
set output '$FIG/profiles.svg'
$GP_STYLE
set multiplot layout 3,1 title "Joint 2 from 0 to 1 rad in T = 2 s (pickplace traj ptp --csv)"
set lmargin 12
set ylabel 'q [rad]'
plot for [p in "cubic quintic lspb scurve"] '$DATA/'.p.'.csv' using 1:3 every ::1 with lines lw 2 title p
set ylabel 'qd [rad/s]'
unset key
plot for [p in "cubic quintic lspb scurve"] '$DATA/'.p.'.csv' using 1:9 every ::1 with lines lw 2 title p
set ylabel 'qdd [rad/s^2]'
set xlabel 't [s]'
plot for [p in "cubic quintic lspb scurve"] '$DATA/'.p.'.csv' using 1:15 every ::1 with lines lw 2 title p
unset multiplot
GP

# Cubic with boundary velocities (the report's CubicTrajectory): qd(0) = 0.5, qd(T) = -0.25.
"$PICKPLACE" traj ptp --from 0,0,0,0,0,0 --to 0,1,0,0,0,0 --profile cubic --duration 2 \
  --from-velocity 0,0.5,0,0,0,0 --to-velocity 0,-0.25,0,0,0,0 --dt 0.005 --csv "$DATA/cubic-v.csv" 2>/dev/null
gnuplot <<GP
$GP_TERM
set output '$FIG/cubic-boundary-velocities.svg'
$GP_STYLE
set multiplot layout 2,1 title "Cubic with boundary velocities: q(0)=0, q(2)=1 rad, qd(0)=0.5, qd(2)=-0.25 rad/s"
set lmargin 12
set ylabel 'q [rad]'
plot '$DATA/cubic-v.csv' using 1:3 every ::1 with lines lw 2 title 'q_2'
set ylabel 'qd [rad/s]'
set xlabel 't [s]'
plot '$DATA/cubic-v.csv' using 1:9 every ::1 with lines lw 2 title 'qd_2'
unset multiplot
GP

# --- Synchronised PTP: six joints, one duration (minimum time under the limits) ------------
"$PICKPLACE" traj ptp --from 0,0,0,0,0,0 --to 90,-30,45,120,-60,180 --deg --profile lspb \
  --dt 0.005 --csv "$DATA/sync.csv" 2>/dev/null
gnuplot <<GP
$GP_TERM
set output '$FIG/ptp-synchronised.svg'
$GP_STYLE
set multiplot layout 2,1 title "Synchronised PTP (LSPB), home to (90, -30, 45, 120, -60, 180) deg: every joint starts and ends together"
set lmargin 12
set ylabel 'q [deg]'
plot for [j=1:6] '$DATA/sync.csv' using 1:(column(j+1)*180/pi) every ::1 with lines lw 2 title 'q'.j
set ylabel 'qd [deg/s]'
set xlabel 't [s]'
unset key
plot for [j=1:6] '$DATA/sync.csv' using 1:(column(j+7)*180/pi) every ::1 with lines lw 2 title 'qd'.j
unset multiplot
GP

# --- Joint space versus task space between the same two poses ----------------------------
"$PICKPLACE" traj lin --from-pose 170,0,60,180,0,0 --to-pose 0,170,60,180,0,0 --mm --deg \
  --speed 0.3 --dt 0.005 --csv "$DATA/lin.csv" 2>/dev/null
from=$(sed -n 2p "$DATA/lin.csv" | cut -d, -f2-7)
to=$(tail -1 "$DATA/lin.csv" | cut -d, -f2-7)
"$PICKPLACE" traj ptp --from "$from" --to "$to" --profile lspb --dt 0.005 --csv "$DATA/ptp.csv" 2>/dev/null
gnuplot <<GP
$GP_TERM
set output '$FIG/joint-vs-task.svg'
$GP_STYLE
set multiplot layout 1,2 title "(170, 0, 60) mm to (0, 170, 60) mm, tool pointing down"
set size ratio -1
set xlabel 'x [mm]'; set ylabel 'y [mm]'
set title 'TCP path seen from above'
plot '$DATA/lin.csv' using (\$20*1000):(\$21*1000) every ::1 with lines lw 3 title 'LIN (task space)', \
     '$DATA/ptp.csv' using (\$20*1000):(\$21*1000) every ::1 with lines lw 3 dt 2 title 'PTP (joint space)'
set size noratio
set title 'TCP height'
set xlabel 't / T'; set ylabel 'z [mm]'
set yrange [0:100]
set key bottom left
stats '$DATA/lin.csv' using 1 every ::1 nooutput name 'L'
stats '$DATA/ptp.csv' using 1 every ::1 nooutput name 'P'
plot '$DATA/lin.csv' using (\$1/L_max):(\$22*1000) every ::1 with lines lw 3 title 'LIN', \
     '$DATA/ptp.csv' using (\$1/P_max):(\$22*1000) every ::1 with lines lw 3 dt 2 title 'PTP'
unset multiplot
GP

# Time scaling along the line: TCP speed |dp/dt| (finite differences of the samples) and the
# joint velocities the IK turns it into.
awk -F, 'NR>2 { dt=$1-t; if (dt>0) { v=sqrt(($20-x)^2+($21-y)^2+($22-z)^2)/dt; print (t+$1)/2 "," v*1000 } }
         NR>1 { t=$1; x=$20; y=$21; z=$22 }' "$DATA/lin.csv" >"$DATA/lin-speed.csv"
gnuplot <<GP
$GP_TERM
set output '$FIG/lin-time-scaling.svg'
$GP_STYLE
set multiplot layout 2,1 title "LIN (170, 0, 60) to (0, 170, 60) mm, TCP speed limit 300 mm/s: slowed where joint 1 reaches its 120 deg/s"
set lmargin 12
set ylabel '|v_{TCP}| [mm/s]'
plot '$DATA/lin-speed.csv' using 1:2 with lines lw 2 title 'TCP speed'
set ylabel 'qd [rad/s]'
set xlabel 't [s]'
set key top left
plot for [j=1:6] '$DATA/lin.csv' using 1:(column(j+7)) every ::1 with lines lw 2 title 'qd'.j
unset multiplot
GP

# --- The pick-and-place cycle --------------------------------------------------------------
"$PICKPLACE" plan --csv "$DATA/plan.csv" --json "$DATA/plan.json" >/dev/null
python3 - "$DATA/plan.json" "$DATA/stages.gp" "$DATA/stage-points.csv" "$DATA/plan.csv" <<'PY'
import json, sys
plan = json.load(open(sys.argv[1]))
gp = open(sys.argv[2], "w")
for i, s in enumerate(plan["stages"]):
    gp.write(f"set arrow from {s['start_s']},graph 0 to {s['start_s']},graph 1 nohead lc rgb '#999999' dt 3\n")
    mid = 0.5 * (s["start_s"] + s["end_s"])
    gp.write(f"set label {i+1} '{i+1}' at {mid},graph 0.95 center font ',11'\n")
# TCP position at each stage end, for the path figure.
rows = [l.split(",") for l in open(sys.argv[4]).read().split("\n")[1:] if l]
points = {}  # stages ending at the same point share one label: "1 4"
for i, s in enumerate(plan["stages"]):
    r = rows[min(s["last_sample"], len(rows) - 1)]
    xyz = tuple(round(float(v) * 1000, 1) for v in r[19:22])
    points.setdefault(xyz, []).append(str(i + 1))
with open(sys.argv[3], "w") as out:
    for xyz, stages in points.items():
        out.write(f"{xyz[0]},{xyz[1]},{xyz[2]},{' '.join(stages)}\n")
PY
gnuplot <<GP
$GP_TERM
set output '$FIG/pick-place-joints.svg'
$GP_STYLE
set key outside right top
load '$DATA/stages.gp'
set title "Default pick-and-place cycle (pickplace plan): joints over time, stages 1-9 marked"
set xlabel 't [s]'; set ylabel 'q [deg]'
plot for [j=1:6] '$DATA/plan.csv' using 1:(column(j+1)*180/pi) every 10::1 with lines lw 2 title 'q'.j, \
     '$DATA/plan.csv' using 1:(\$23*50) every 10::1 with lines lw 2 dt 2 lc rgb '#555555' title 'gripper (50 = closed)'
GP
gnuplot <<GP
$GP_TERM
set output '$FIG/pick-place-path.svg'
$GP_STYLE
unset key
set title "TCP path of the cycle [mm]: pick at (170, 0, 0), place at (0, 170, 0); the numbers are the stages ending there"
set xlabel 'x'; set ylabel 'y'; set zlabel 'z'
set view 62, 28
set xyplane at 0
set zrange [0:360]
splot '$DATA/plan.csv' using (\$20*1000):(\$21*1000):(\$22*1000) every 10::1 with lines lw 2 lc rgb '#1f77b4', \
      '$DATA/stage-points.csv' using 1:2:3 with points pt 7 ps 1 lc rgb '#d62728', \
      '$DATA/stage-points.csv' using 1:2:3:(stringcolumn(4)) with labels offset 1.2,0.6 left font ',12'
GP
# --- Zones: the same cycle with 10 mm zones beside the stopped one --------------------------
"$PICKPLACE" plan examples/pick_place.yaml --csv "$DATA/stopped.csv" >/dev/null
"$PICKPLACE" plan examples/pick_place_zones.yaml --csv "$DATA/zones.csv" >/dev/null
for c in stopped zones; do  # TCP speed [mm/s] by finite differences of the samples
  awk -F, 'NR>2 { dt=$1-t; if (dt>0) { v=sqrt(($20-x)^2+($21-y)^2+($22-z)^2)/dt; print (t+$1)/2 "," v*1000 } }
           NR>1 { t=$1; x=$20; y=$21; z=$22 }' "$DATA/$c.csv" >"$DATA/$c-speed.csv"
done
gnuplot <<GP
set terminal svg size 1100,520 dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'
set output '$FIG/pick-place-zones.svg'
$GP_STYLE
set multiplot layout 1,2 title 'Default cycle stopped at every point and with zone: 10 mm at every intermediate point (examples/pick\_place\_zones.yaml)'
set title 'TCP path near the pick, seen from the side [mm]'
set size ratio -1
set xlabel 'x'; set ylabel 'z'
set xrange [140:200]; set yrange [20:80]
set key top left
set object 1 circle at 170,50 size 10 fc rgb '#bbbbbb' fs transparent solid 0.2 border lc rgb '#888888'
plot '$DATA/stopped.csv' using (\$20*1000):(\$22*1000) every ::1 with lines lw 4 lc rgb '#999999' title 'stopped', \
     '$DATA/zones.csv' using (\$20*1000):(\$22*1000) every ::1 with lines lw 2 lc rgb '#d62728' title 'zone 10 mm'
unset object 1
set size noratio
set autoscale
set title 'TCP speed over the cycle'
set xlabel 't [s]'; set ylabel '|v_{TCP}| [mm/s]'
set key top right
plot '$DATA/stopped-speed.csv' using 1:2 with lines lw 3 lc rgb '#999999' title 'stopped', \
     '$DATA/zones-speed.csv' using 1:2 with lines lw 2 lc rgb '#d62728' title 'zone 10 mm'
unset multiplot
GP
echo "make_docs: figures written to $FIG"
ls "$FIG"
