#!/usr/bin/env bash
# The whole chain for one robot description, end to end:
#   1. build_models --robot: sample, label and train P and M for it, export the model headers
#      into OUT/include (a directory of their own, not firmware/models);
#   2. a build of the planner tools against those headers (CMake FMP_ROBOT, FMP_MODELS_DIR)
#      in OUT/build;
#   3. Table I against the robot's true simulator (evaluate, with the ground truth and the
#      closed loop) in OUT/eval;
#   4. a short lockstep HIL run (planner_node against hil_plant --robot over vcan0) in OUT/hil,
#      when a CAN-capable kernel or the user-mode-linux guest is available (skipped otherwise):
#      every apex answered in time, the log exact, and at least 90 % of the answers plans.
# The checks need models worth the name: the default configuration (about 80 s of training on
# 2 cores); `tiny` runs the chain but its models fail the HIL's plan share.
#
# Usage: scripts/robot-chain.sh ROBOT.json OUT [--config tiny|default|full (default)] [--tasks T (200)]
#                               [--hil-steps K (1000)] [--host-build DIR (build/host)]
# Exit status: 0 when every stage ran and its checks held, 1 when a check failed, 2 on a
# stage that could not run (a build failure, a refused description).
set -uo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

if [ $# -lt 2 ]; then
  sed -n '2,19p' "$0" >&2
  exit 2
fi
robot=$(realpath "$1")
out=$(realpath -m "$2")
shift 2
config=default tasks=200 hil_steps=1000 host_build=$here/build/host
while [ $# -gt 0 ]; do
  case $1 in
    --config) config=$2; shift 2 ;;
    --tasks) tasks=$2; shift 2 ;;
    --hil-steps) hil_steps=$2; shift 2 ;;
    --host-build) host_build=$(realpath "$2"); shift 2 ;;
    *) echo "robot-chain: unknown option $1" >&2; exit 2 ;;
  esac
done
name=$(basename "$robot" .json)
start=$SECONDS
stage() { echo "robot-chain[$name]: $* ($((SECONDS - start)) s)"; }

mkdir -p "$out"
stage "1. models ($config) for $robot"
"$host_build/bin/build_models" --robot "$robot" --config "$config" --seed 1 --out "$out/models" \
  --export-to "$out/include" --quiet --no-compare >"$out/models.log" 2>&1 || {
  tail -20 "$out/models.log" >&2
  echo "robot-chain[$name]: build_models failed" >&2
  exit 2
}
grep -q "\"$name\"" "$out/include/fmp/models/failure_margin.hpp" || {
  echo "robot-chain[$name]: the exported header does not name the robot" >&2
  exit 1
}

stage "2. the planner tools against $out/include"
generator=()
command -v ninja >/dev/null && [ ! -f "$out/build/CMakeCache.txt" ] && generator=(-G Ninja)
cmake -S "$here" -B "$out/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DFMP_ROBOT="$robot" \
  -DFMP_MODELS_DIR="$out/include" -DFMP_BUILD_TESTS=OFF -DFMP_BUILD_BENCHMARKS=OFF -DFMP_WITH_IPOPT=OFF \
  -DFMP_INSTALL=OFF >"$out/configure.log" 2>&1 || {
  tail -20 "$out/configure.log" >&2
  exit 2
}
targets=(evaluate plan)
[ -d /sys/class/net ] && targets+=(planner_node hil_plant candump_decode)
cmake --build "$out/build" -j2 --target "${targets[@]}" >"$out/build.log" 2>&1 || {
  grep -E "error|Error" "$out/build.log" | head -20 >&2
  exit 2
}

stage "3. Table I, $tasks tasks"
"$out/build/bin/evaluate" --tasks "$tasks" --seed 1 --plot off --quiet --out "$out/eval" >"$out/eval.log" 2>&1 || {
  tail -20 "$out/eval.log" >&2
  exit 1
}
python3 - "$out/eval/summary.json" "$name" <<'EOF' || exit 1
import json, sys
s = json.load(open(sys.argv[1]))
assert s["robot"]["name"] == sys.argv[2], s["robot"]
bad = []
cells = {c["cell"]: c for c in s["cells"]}
for name, c in cells.items():
    if c["valid"] == 0:
        bad.append(f"{name}: no valid plan")
    # The margin's whole point, whatever the models' size: far fewer plans that fail in the
    # simulator than the same planner without it.
    if c["margin"]:
        plain = cells[name.replace("/margin", "/no-margin")]
        if not c["invalid_pct"] <= 0.5 * plain["invalid_pct"]:
            bad.append(f"{name}: {c['invalid_pct']} % invalid plans, without the margin {plain['invalid_pct']} %")
print("robot-chain: Table I cells (invalid / valid %):",
      ", ".join(f"{c['cell']} {c['invalid_pct']} / {c['valid_pct']}" for c in s["cells"]))
if bad:
    print("robot-chain: FAIL " + "; ".join(bad))
    sys.exit(1)
EOF

stage "4. HIL, $hil_steps lockstep steps"
if [ ! -x "$out/build/bin/hil_plant" ]; then
  echo "robot-chain[$name]: no SocketCAN here, HIL skipped"
else
  # The plot in SI: the description's L0 and sqrt(g L0).
  FMP_HIL_PLOT_SI=$(python3 -c 'import json, sys; p = json.load(open(sys.argv[1]))["physical"]; L = p["leg_rest_length_m"]; print(L, (p["gravity_m_per_s2"] * L) ** 0.5)' "$robot")
  export FMP_HIL_PLOT_SI
  /bin/sh "$here/tests/hil/hil_scenario.sh" "$here/host_tools/hil/run-in-guest.sh" 600 "$out/build/bin" "$out/hil" \
    "$name" "--all-answered --max-misses 0 --exact-log --min-plan-pct 90" --node "--clock plant --horizon 4 --budget-us 20000 --margin on" \
    -- --robot "$robot" --steps "$hil_steps" --seed 1 --goal-every 20
  rc=$?
  if [ $rc -eq 77 ]; then
    echo "robot-chain[$name]: no CAN-capable kernel or guest, HIL skipped"
  elif [ $rc -ne 0 ]; then
    echo "robot-chain[$name]: HIL failed" >&2
    exit 1
  fi
fi
stage "done"
