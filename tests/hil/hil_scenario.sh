#!/bin/sh
# One HIL ctest: boots the guest (run-in-guest.sh), runs node + plant there as two processes
# (hil_closed_loop.sh), then judges the summaries on the host (hil_check.py).
#   hil_scenario.sh RUNNER TIMEOUT BIN OUT NAME "CHECK_ARGS" [--junk MS] [--node "ARGS"] -- PLANT_ARGS...
set -u
RUNNER=$1; TMO=$2; BIN=$3; OUT=$4; NAME=$5; CHECKS=$6; shift 6
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$OUT"
start=$(date +%s)
"$RUNNER" --timeout "$TMO" --rw "$OUT" -- /bin/sh "$here/hil_closed_loop.sh" "$BIN" "$OUT" "$NAME" "$@"
rc=$?
echo "hil_scenario[$NAME]: guest run exit $rc, wall $(( $(date +%s) - start )) s"
[ $rc -eq 77 ] && exit 77
[ $rc -eq 0 ] || { echo "hil_scenario[$NAME]: FAIL (a process crashed, failed or the log did not decode)"; exit 1; }
if command -v gnuplot > /dev/null 2>&1; then
  # FMP_HIL_PLOT_SI="L0 SPEED" (m, m/s): draw the apex states in SI (plot_run.gp).
  si=""
  [ -n "${FMP_HIL_PLOT_SI:-}" ] && si=$(echo "$FMP_HIL_PLOT_SI" | awk '{printf "length=%s; speed=%s;", $1, $2}')
  gnuplot -e "csv='$OUT/$NAME.csv'; out='$OUT/$NAME.png'; title='$NAME'; $si" "$here/../../host_tools/hil/plot_run.gp" 2> /dev/null &&
    echo "hil_scenario[$NAME]: plot $OUT/$NAME.png"
fi
# shellcheck disable=SC2086
python3 "$here/hil_check.py" "$NAME" "$OUT" $CHECKS
