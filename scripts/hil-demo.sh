#!/usr/bin/env bash
# hil-demo.sh OUTDIR — a short real-time HIL run with a plot, for the main job.
# The planner node and the aSLIP plant run as two processes on vcan0 (in a user-mode-linux
# guest when the host kernel has no CAN: host_tools/hil/run-in-guest.sh), real-time clock
# (l0 = 1 m: one time unit = 0.319 s; the action is due at touchdown), random goals, light
# sensor noise and one push. Writes OUTDIR/demo.{csv,json,png,candump.log,...}.
# Exit: 0 on a completed run (falls are reported, not judged: see the hil ctests), 0 with a
# note when no CAN-capable kernel is available (skipped), 1 when a process failed or crashed.
set -uo pipefail
OUT=${1:?usage: hil-demo.sh OUTDIR}
STEPS=${FMP_HIL_DEMO_STEPS:-100}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${FMP_BUILD_DIR:-$root/build/host}
BIN=$BUILD/bin
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
for t in planner_node hil_plant candump_decode; do
  [ -x "$BIN/$t" ] || { echo "hil-demo: $BIN/$t not built (build targets planner_node hil_plant candump_decode); skipped"; exit 0; }
done
"$root/host_tools/hil/run-in-guest.sh" --timeout 300 --rw "$OUT" -- /bin/sh "$root/tests/hil/hil_closed_loop.sh" \
  "$BIN" "$OUT" demo --node "--horizon 4 --margin on --budget-us 20000 --deadline-us 60000" \
  -- --clock realtime --leg-length-m 1.0 --steps "$STEPS" --seed 7 --goal-every 25 \
     --noise-y 0.001 --noise-xd 0.002 --push 80:0.2
rc=$?
if [ $rc -eq 77 ]; then echo "hil-demo: no kernel with CAN available (vcan or user-mode-linux); skipped"; exit 0; fi
[ $rc -eq 0 ] || { echo "hil-demo: FAILED (exit $rc)"; exit 1; }
if command -v gnuplot > /dev/null 2>&1; then
  gnuplot -e "csv='$OUT/demo.csv'; out='$OUT/demo.png'; title='HIL demo, real time (l0 = 1 m), $STEPS steps'" \
    "$root/host_tools/hil/plot_run.gp" && echo "hil-demo: plot $OUT/demo.png"
else
  echo "hil-demo: gnuplot not installed; no plot"
fi
echo "hil-demo: summary $OUT/demo.json"
exit 0
