#!/usr/bin/env bash
# The main job, end to end on its embedded defaults:
#   1. build the host tools it uses (Release),
#   2. simulate a few hops of the aSLIP hopper (trajectory CSV + plot),
#   3. learned models: sample, label, train, export, report (configuration "default"),
#   4. later stages (evaluation, HIL) when their tools exist.
# Everything lands in out/ (override with OUT=...). Re-running is safe.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-out}
bash scripts/install-deps.sh
cmake --preset host >/dev/null
# Only the tools the job runs (the test suite builds the rest: scripts/test.sh).
cmake --build --preset host -j"$(nproc)" --target aslip build_models evaluate planner_node hil_plant candump_decode
BIN=build/host/bin
mkdir -p "$OUT/demo"

echo "== 1. simulator demonstration: 4 hops at the running fixed point"
"$BIN/aslip" trajectory --y 1.05 --xd 0.5 --alpha 0.18898 --dL 0.03350 --hops 4 \
  --out "$OUT/demo/trajectory.csv" --plot "$OUT/demo/trajectory.png"

echo "== 2. learned models (sample, label, train, export, report)"
"$BIN/build_models" --config "${MODELS_CONFIG:-default}" --out "$OUT/models" --quiet
sed -n '1,200p' "$OUT/models/report.md" | grep -E "^(Data|Weighted|Chosen|\| )" || true

if [ -x "$BIN/evaluate" ]; then
  echo "== 3. planning evaluation (Table I)"
  # SQP on 1000 tasks (seconds) and, side by side, Ipopt on the first 50 (about 2 minutes).
  "$BIN/evaluate" --out "$OUT/eval" ${EVAL_ARGS:---tasks 1000}
  "$BIN/evaluate" --out "$OUT/eval-vs-ipopt" --solver both --tasks 50 --ipopt-max-cpu 1 --plot off || true
fi
if [ -x scripts/hil-demo.sh ]; then
  echo "== 4. hardware-in-the-loop demonstration over SocketCAN"
  bash scripts/hil-demo.sh "$OUT/hil"
fi
echo "== main job done: results in $OUT/"
