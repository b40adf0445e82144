#!/bin/sh
# Runs inside the guest (or on a host with vcan0): node + plant as two processes on vcan0,
# cangen junk at high load, candump capturing the run, the log decoded afterwards.
# Usage: hil_can_test.sh PEER_BINARY OUT_DIR [APEX_COUNT]
set -u
PEER=$1
OUT=$2
N=${3:-2000}
IF=${FMP_HIL_IFACE:-vcan0}
mkdir -p "$OUT"
rm -f "$OUT"/candump.log "$OUT"/node.txt "$OUT"/plant.txt "$OUT"/decode.txt

candump -L "$IF" > "$OUT/candump.log" 2> "$OUT/candump.err" &
DUMP=$!
"$PEER" node --iface "$IF" --idle-timeout-s 60 > "$OUT/node.txt" 2>&1 &
NODE=$!
sleep 0.3
# Junk: random ids/lengths/payloads at ~5000 frames/s, plus frames on the ApexState id with a
# bad CRC (payload 00 11 .. 77: CRC would be 0x60, byte 0 is 0x00).
cangen "$IF" -g 0.2 -n 25000 > /dev/null 2>&1 &
J1=$!
cangen "$IF" -g 1 -n 5000 -I 100 -L 8 -D 0011223344556677 > /dev/null 2>&1 &
J2=$!
"$PEER" plant --iface "$IF" --count "$N" --period-us 2000 --answer-timeout-ms 1000 > "$OUT/plant.txt" 2>&1
PRC=$?
wait $NODE
NRC=$?
kill $J1 $J2 2>/dev/null
wait $J1 $J2 2>/dev/null
sleep 0.2
kill $DUMP 2>/dev/null
wait $DUMP 2>/dev/null
# candump drops frames under the cangen flood (it logged 79-95 % of the run here): the log
# must decode cleanly, but need only hold a quarter of the run.
"$PEER" decode-log "$OUT/candump.log" --min-ok $((N / 4)) > "$OUT/decode.txt" 2>&1
DRC=$?

cat "$OUT/node.txt" "$OUT/plant.txt" "$OUT/decode.txt"
echo "hil_can_test: plant=$PRC node=$NRC decode-log=$DRC"
[ $PRC -eq 0 ] && [ $NRC -eq 0 ] && [ $DRC -eq 0 ]
