#!/bin/sh
# Runs inside the guest (or on a host with vcan0): node + plant as two processes on vcan0,
# junk traffic by count, candump capturing the run, the log decoded afterwards.
# Usage: hil_can_test.sh PEER_BINARY OUT_DIR [APEX_COUNT]
set -u
PEER=$1
OUT=$2
N=${3:-2000}
IF=${FMP_HIL_IFACE:-vcan0}
mkdir -p "$OUT"
rm -f "$OUT"/candump.log "$OUT"/node.txt "$OUT"/plant.txt "$OUT"/decode.txt

candump -L -r 8388608 "$IF" > "$OUT/candump.log" 2> "$OUT/candump.err" &
DUMP=$!
"$PEER" node --iface "$IF" --idle-timeout-s 60 > "$OUT/node.txt" 2>&1 &
NODE=$!
sleep 0.3
# Junk by count, sent by the plant after every apex: 10 random frames on foreign identifiers
# and 2 on the ApexState identifier with a bad CRC (the node must reject them), so the test
# does not depend on how fast cangen or the guest runs.
"$PEER" plant --iface "$IF" --count "$N" --period-us 2000 --junk-per-apex 10 --bad-crc-per-apex 2 > "$OUT/plant.txt" 2>&1
PRC=$?
wait $NODE
NRC=$?
sleep 0.2
kill $DUMP 2>/dev/null
wait $DUMP 2>/dev/null
# candump can lose frames when the guest is starved (its socket overflows): the log must
# decode cleanly and hold at least a quarter of the run.
"$PEER" decode-log "$OUT/candump.log" --min-ok $((N / 4)) > "$OUT/decode.txt" 2>&1
DRC=$?

cat "$OUT/node.txt" "$OUT/plant.txt" "$OUT/decode.txt"
echo "hil_can_test: plant=$PRC node=$NRC decode-log=$DRC"
[ $PRC -eq 0 ] && [ $NRC -eq 0 ] && [ $DRC -eq 0 ]
