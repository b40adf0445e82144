#!/usr/bin/env bash
# hil-bench.sh [OUTDIR] — wall-clock HIL measurement: the planner node against the aSLIP plant
# in real time (l0 = 1 m, the action due at touchdown) with faults and cangen junk on the bus,
# in the user-mode-linux guest when the host kernel has no CAN. It reports, and asserts
# nothing about: the junk rate the bus carried, the planner's latency over the bus (median,
# p99, max), deadline misses and falls. The lockstep ctests (tests/hil) are the pass/fail
# tests; these figures depend on the machine and its load.
# Environment: FMP_HIL_BENCH_STEPS (default 600), FMP_HIL_BENCH_JUNK_PROCS (default 3),
# FMP_HIL_BENCH_JUNK_GAP_MS (default 0.25), FMP_BUILD_DIR (default build/host).
# Exit: 0 when the run completed (or was skipped: no CAN-capable kernel), 1 when a process failed.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OUT=${1:-$root/out/hil-bench}
STEPS=${FMP_HIL_BENCH_STEPS:-600}
PROCS=${FMP_HIL_BENCH_JUNK_PROCS:-3}
GAP=${FMP_HIL_BENCH_JUNK_GAP_MS:-0.25}
BIN=${FMP_BUILD_DIR:-$root/build/host}/bin
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
for t in planner_node hil_plant candump_decode; do
  [ -x "$BIN/$t" ] || { echo "hil-bench: $BIN/$t not built (cmake --build --preset host); skipped"; exit 0; }
done
"$root/host_tools/hil/run-in-guest.sh" --timeout 600 --rw "$OUT" -- /bin/sh "$root/tests/hil/hil_closed_loop.sh" \
  "$BIN" "$OUT" bench --junk "$GAP" --junk-procs "$PROCS" \
  --node "--horizon 4 --margin on --budget-us 20000 --deadline-us 60000" \
  -- --clock realtime --leg-length-m 1.0 --steps "$STEPS" --seed 2 --goal-every 20 \
     --drop-pct 5 --corrupt-pct 2 --duplicate-pct 2 --delay-pct 2 --delay-ms 5 \
     --noise-y 0.002 --noise-xd 0.005 --push 100:0.3,300:-0.3 > "$OUT/bench.log" 2>&1
rc=$?
if [ $rc -eq 77 ]; then echo "hil-bench: no kernel with CAN available (vcan or user-mode-linux); skipped"; exit 0; fi
[ $rc -eq 0 ] || { echo "hil-bench: FAILED (exit $rc), see $OUT/bench.log"; exit 1; }
python3 - "$OUT" "$STEPS" "$PROCS" "$GAP" <<'EOF'
import json, os, sys
out, steps, procs, gap = sys.argv[1:5]
s = json.load(open(os.path.join(out, "bench.json")))
d = json.load(open(os.path.join(out, "bench.decode.json")))
span = max(d["seconds"], 1e-9)
lat = s["latency_us"]
print(f"hil-bench: real time, {s['steps']} steps in {s['wall_s']:.1f} s; junk {procs} cangen x 1 frame / {gap} ms")
print(f"hil-bench: bus {d['frames_per_s']:.0f} frames/s logged ({d['load_percent_500k']:.0f} % of 500 kbit/s), "
      f"junk {d['foreign'] / span:.0f} frames/s, candump dropped {d['candump_dropped']}")
print(f"hil-bench: latency over the bus: median {lat['median']:.0f} us, p99 {lat['p99']:.0f} us, max {lat['max']:.0f} us")
print(f"hil-bench: answered {s['answered']}, deadline misses {s['deadline_misses']}, late {s['late_answers']}, "
      f"falls {s['falls']}, fallbacks {s['fallbacks']} {s['fallbacks_by_source']}")
EOF
