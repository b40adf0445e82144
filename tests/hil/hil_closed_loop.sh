#!/bin/sh
# Runs inside the guest (or on a host with vcan0): the planner node (planner_node) and the
# aSLIP plant (hil_plant) as two processes on vcan0, candump capturing the bus, optional cangen
# junk; afterwards the candump log is decoded with the firmware/DBC decoder (candump_decode).
#   hil_closed_loop.sh BIN_DIR OUT_DIR NAME [--junk GAP_MS] [--junk-procs K] [--node "ARGS"] [--restartable]
#                      -- PLANT_ARGS...
# --restartable: the node runs under a supervisor loop that writes its pid to NAME.node.pid
# (passed to the plant as --node-pid-file) and, after the plant SIGKILLs it
# (hil_plant --node-restart), starts a new one when the plant creates NAME.node.pid.restart.
# NAME.node.json is then the last node's summary; the killed ones write none.
# --junk: K cangen processes (default 1), each sending a random frame every GAP_MS ms: wall-clock
# load for real-time measurements (scripts/hil-bench.sh). Lockstep tests inject junk by count
# through the plant instead (hil_plant --junk-per-step), so they do not depend on load.
# Writes OUT_DIR/NAME.{csv,json,node.json,node.txt,plant.txt,candump.log,decode.txt,decode.json}. Exit status:
# 0 if both processes exited 0 and the log decoded; else 1. The numbers are judged by the
# caller (hil_check.sh) so that a failure says which one.
set -u
BIN=$1; OUT=$2; NAME=$3; shift 3
JUNK=""; JPROCS=1; NODE_ARGS=""; RESTARTABLE=""
while [ $# -gt 0 ]; do
  case $1 in
    --restartable) RESTARTABLE=1; shift ;;
    --junk) JUNK=$2; shift 2 ;;
    --junk-procs) JPROCS=$2; shift 2 ;;
    --node) NODE_ARGS=$2; shift 2 ;;
    --) shift; break ;;
    *) break ;;
  esac
done
IF=${FMP_HIL_IFACE:-vcan0}
END_MARK=7FF#464D50454E44  # "FMPEND"
mkdir -p "$OUT"
P="$OUT/$NAME"
PIDF=$P.node.pid
rm -f "$P".csv "$P".json "$P".node.json "$P".node.txt "$P".plant.txt "$P".candump.log "$P".decode.txt "$PIDF" "$PIDF".restart

# -d: candump reports the frames its own socket dropped (DROPCOUNT lines, counted by
# candump_decode), so the log can be checked exactly; -r 64 MiB and a log on the local tmpfs
# (copied out afterwards) let it keep up with a lockstep run, which is paced by the node only.
LOG=$(mktemp /dev/shm/fmp-candump.XXXXXX 2> /dev/null || mktemp /tmp/fmp-candump.XXXXXX 2> /dev/null) || LOG=$P.candump.tmp
# -D: candump survives the interface going down (hil_plant --iface-down).
candump -L -d -D -r 67108864 "$IF" > "$LOG" 2> "$P.candump.err" &
DUMP=$!
PLANT_EXTRA=""
: > "$P.node.txt"
if [ -n "$RESTARTABLE" ]; then
  (
    life=1
    while :; do
      # shellcheck disable=SC2086
      "$BIN/planner_node" --iface "$IF" $NODE_ARGS --duration-s 3000 --summary "$P.node.json" >> "$P.node.txt" 2>&1 &
      echo $! > "$PIDF"
      wait $!
      rc=$?
      [ $rc -eq 137 ] || exit $rc  # not killed by the plant: the run is over
      echo "node: life $life killed (SIGKILL); waiting for the plant's restart request" >> "$P.node.txt"
      give_up=$(( $(date +%s) + 600 ))
      until [ -e "$PIDF.restart" ] || [ "$(date +%s)" -ge $give_up ]; do sleep 0.02; done
      [ -e "$PIDF.restart" ] || exit 1
      rm -f "$PIDF.restart"
      life=$((life + 1))
    done
  ) &
  NODE=$!
  PLANT_EXTRA="--node-pid-file $PIDF"
else
  # shellcheck disable=SC2086
  "$BIN/planner_node" --iface "$IF" $NODE_ARGS --duration-s 3000 --summary "$P.node.json" >> "$P.node.txt" 2>&1 &
  NODE=$!
fi
JPID=""
if [ -n "$JUNK" ]; then
  # Random identifiers, lengths and payloads (cangen defaults), one frame every JUNK ms.
  j=0
  while [ $j -lt "$JPROCS" ]; do
    cangen "$IF" -g "$JUNK" > /dev/null 2>&1 &
    JPID="$JPID $!"
    j=$((j + 1))
  done
fi
sleep 0.5
# shellcheck disable=SC2086
"$BIN/hil_plant" --iface "$IF" --csv "$P.csv" --json "$P.json" $PLANT_EXTRA "$@" > "$P.plant.txt" 2>&1
PRC=$?
# The plant sent Mode=stopped: the node exits by itself; SIGTERM if it did not within 10 s.
i=0
while kill -0 $NODE 2> /dev/null && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
kill -0 $NODE 2> /dev/null && { echo "node still running: SIGTERM"; kill -TERM $NODE; }
wait $NODE
NRC=$?
# shellcheck disable=SC2086
[ -n "$JPID" ] && { kill $JPID 2> /dev/null; wait $JPID 2> /dev/null; }
# An end marker (foreign identifier 0x7FF): once candump has logged it, it has logged or
# reported dropped every frame before it, however far behind it ran.
cansend "$IF" "$END_MARK"
give_up=$(( $(date +%s) + 60 ))
until grep -q "$END_MARK" "$LOG" 2> /dev/null || [ "$(date +%s)" -ge $give_up ]; do sleep 0.1; done
kill $DUMP 2> /dev/null
wait $DUMP 2> /dev/null
cp "$LOG" "$P.candump.log"
rm -f "$LOG"
"$BIN/candump_decode" "$P.candump.log" --json "$P.decode.json" > "$P.decode.txt" 2>&1
DRC=$?
cat "$P.node.txt" "$P.plant.txt" "$P.decode.txt"
echo "hil_closed_loop[$NAME]: plant=$PRC node=$NRC decode=$DRC"
[ $PRC -eq 0 ] && [ $NRC -eq 0 ] && [ $DRC -eq 0 ]
