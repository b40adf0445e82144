#!/usr/bin/env bash
# measure.sh: runs every measurement of the project and writes docs/results.md from the
# outputs. Each section of the file names the commit, the date, the machine and the commands
# that produced its figures; nothing in it is typed by hand.
#
#   bash scripts/measure.sh [--quick] [--only SECTION[,SECTION...]] [--out FILE] [--work DIR]
#                           [--build-dir DIR] [--no-build] [--jobs N] [--models-config NAME]
#   bash scripts/measure.sh --check FILE | --check-quick FILE
#
# Sections: sim, models, table1, ipopt, hs, planner, qp, qppeers, m7, hil, robots (the default:
# all of them) and suite (the whole test suite, timed; only when named in --only).
# qppeers needs source checkouts of eiquadprog and DAQP in FMP_EIQUADPROG_SOURCE_DIR and
# FMP_DAQP_SOURCE_DIR (neither is a Debian package); without them it says so.
#   --quick          small task counts and short benchmark times; skips ipopt, qppeers, m7, hil
#                    and robots
#   --only LIST      regenerate these sections; the others are kept from FILE as they are
#   --out FILE       where to write (default docs/results.md)
#   --work DIR       raw outputs of every command (default out/measure)
#   --build-dir DIR  the host build (default build/host, the `host` preset)
#   --no-build       use the binaries as they are (the ctest does); a missing one fails its section
#   --jobs N         parallel build jobs (default nproc)
#   --models-config  the build_models configuration to train when no report of the committed
#                    models is found (default: full; with --quick: default)
#   --check FILE     check that FILE is this script's output of a full run: the stamp header,
#                    every section stamped with its commands and its figures (exit 1 if not)
#   --check-quick FILE  the same for the output of --quick (its skipped sections allowed)
# Exit status: 0 when every selected section was measured or deliberately skipped, 1 when a
# measurement failed (the file is still written, the section says what failed), 64 usage error.
# On 2 cores the measurements of a full run take about 20 minutes (the HIL runs and Ipopt the
# longest), plus rebuilding whatever changed, plus a few minutes of model training
# (build_models --config full) when no report of the committed models can be reused.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

# main: everything but the formatter; called on the last line, once write_formatter is defined.
main() {
ALL_SECTIONS=(sim models table1 ipopt hs planner qp qppeers m7 hil robots suite)
DEFAULT_SECTIONS=(sim models table1 ipopt hs planner qp qppeers m7 hil robots)
QUICK=0
ONLY=""
OUT=docs/results.md
WORK=out/measure
BUILD=build/host
BUILD_SET=0
DO_BUILD=1
JOBS=$(nproc)
MODELS_CONFIG=""
CHECK=""
CHECK_MODE=strict

usage() { sed -n '2,/^set -euo/p' "$0" | sed -e '$d' -e 's/^# \{0,1\}//'; }
die_usage() { echo "measure.sh: $*" >&2; echo "usage: bash scripts/measure.sh [--quick] [--only LIST] [--out FILE] [--work DIR] [--build-dir DIR] [--no-build] [--jobs N] [--models-config NAME] | --check FILE | --check-quick FILE" >&2; exit 64; }
need_value() { [ $# -ge 2 ] && [ -n "$2" ] && [ "${2#--}" = "$2" ] || die_usage "$1 needs a value"; }
while [ $# -gt 0 ]; do
  case $1 in
    --quick) QUICK=1; shift ;;
    --only) need_value "$@"; ONLY=$2; shift 2 ;;
    --out) need_value "$@"; OUT=$2; shift 2 ;;
    --work) need_value "$@"; WORK=$2; shift 2 ;;
    --build-dir) need_value "$@"; BUILD=$2; BUILD_SET=1; shift 2 ;;
    --no-build) DO_BUILD=0; shift ;;
    --jobs) need_value "$@"; JOBS=$2; shift 2 ;;
    --models-config) need_value "$@"; MODELS_CONFIG=$2; shift 2 ;;
    --check) need_value "$@"; CHECK=$2; shift 2 ;;
    --check-quick) need_value "$@"; CHECK=$2; CHECK_MODE=quick; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) die_usage "unknown argument '$1'" ;;
  esac
done
[[ $JOBS =~ ^[1-9][0-9]*$ ]] || die_usage "--jobs must be a positive integer"
case ${MODELS_CONFIG:-x} in x|tiny|default|full) ;; *) die_usage "--models-config must be tiny, default or full" ;; esac

PY=/usr/bin/python3
[ -x "$PY" ] || PY=$(command -v python3) || { echo "measure.sh: no python3" >&2; exit 70; }
# The formatter (write_formatter, at the end of this file) reads the raw outputs, writes markdown.
if [ -n "$CHECK" ]; then
  FMT=$(mktemp --suffix=.py)
  trap 'rm -f "$FMT"' EXIT
  write_formatter "$FMT"
  "$PY" "$FMT" check "$CHECK" "$CHECK_MODE"
  exit $?
fi
mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd)
FMT=$WORK/measure_fmt.py
write_formatter "$FMT"

# ---- which sections
SECTIONS=()
if [ -n "$ONLY" ]; then
  IFS=, read -r -a asked <<< "$ONLY"
  for s in "${asked[@]}"; do
    ok=0
    for k in "${ALL_SECTIONS[@]}"; do [ "$s" = "$k" ] && ok=1; done
    [ $ok -eq 1 ] || die_usage "unknown section '$s' (sections: ${ALL_SECTIONS[*]})"
    SECTIONS+=("$s")
  done
else
  SECTIONS=("${DEFAULT_SECTIONS[@]}")
fi
[ -n "$MODELS_CONFIG" ] || { [ $QUICK -eq 1 ] && MODELS_CONFIG=default || MODELS_CONFIG=full; }
BIN=$BUILD/bin
BENCH=$BUILD/benchmarks

# ---- the stamp: commit, date, machine
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if [ "$commit" != unknown ] && [ -n "$(git status --porcelain 2>/dev/null)" ]; then commit="$commit-dirty"; fi
date_utc=$(date -u '+%Y-%m-%d %H:%M UTC')
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo 2>/dev/null | head -1)
cxx=""
if [ -f "$BUILD/CMakeCache.txt" ]; then cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$BUILD/CMakeCache.txt"); fi
compiler=$("${cxx:-c++}" --version 2>/dev/null | head -1 || true)
flavour="portable x86-64 (no -march)"
if [ -f "$BUILD/CMakeCache.txt" ] && grep -q '^FMP_HOST_X86_64_V3:BOOL=ON' "$BUILD/CMakeCache.txt"; then flavour="-march=x86-64-v3"; fi
M_ARCH=$(uname -m); M_NPROC=$(nproc); M_KERNEL=$(uname -sr); M_LOAD_START=$(cut -d' ' -f1-3 /proc/loadavg)
export M_COMMIT=$commit M_DATE=$date_utc M_ARCH M_CPU=${cpu:-unknown} M_NPROC M_COMPILER=${compiler:-unknown}
export M_KERNEL M_FLAVOUR=$flavour M_BUILD=$BUILD M_QUICK=$QUICK M_LOAD_START M_REPO=$root

# ---- helpers
show() {  # the command as it reads in the file: paths relative to the repository
  local a out=""
  for a in "$@"; do
    a=${a//$root\//}
    if [[ $a =~ ^[A-Za-z0-9_./=:,+@%-]+$ ]]; then out+="$a "; else out+="\"$a\" "; fi
  done
  printf '%s' "${out% }"
}
run() {  # run SECTION STDOUT-FILE CMD...: records the command, runs it, stderr to STDOUT-FILE.err
  local sec=$1 out=$2; shift 2
  show "$@" >> "$WORK/$sec/commands.txt"; echo >> "$WORK/$sec/commands.txt"
  echo "measure.sh[$sec]: $(show "$@")" >&2
  "$@" > "$out" 2> "$out.err"
}
need() {  # need FILE...: fail the section when a binary is missing
  local f
  for f in "$@"; do [ -x "$f" ] || { echo "not built: $(show "$f")" > "$WORK/$sec/failed.txt"; return 1; }; done
}
build_host() {  # build_host TARGET...: with the host preset (ninja: nothing to do when up to date)
  [ $DO_BUILD -eq 1 ] || return 0
  local todo=("$@")
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    if [ $BUILD_SET -eq 1 ]; then echo "measure.sh: $BUILD is not configured" >&2; return 1; fi
    cmake --preset host > /dev/null
  fi
  if [ $BUILD_SET -eq 1 ]; then
    echo "cmake --build $(show "$BUILD") --target ${todo[*]}" >> "$WORK/$sec/commands.txt"
    cmake --build "$BUILD" -j"$JOBS" --target "${todo[@]}" >&2
  else
    echo "cmake --build --preset host --target ${todo[*]}" >> "$WORK/$sec/commands.txt"
    cmake --build --preset host -j"$JOBS" --target "${todo[@]}" >&2
  fi
}
ctest_command() {  # ctest_command BUILD_DIR TEST OLD NEW: the test's command (NUL-separated, the
  # working directory first), every OLD in it replaced by NEW, so that its output lands in WORK
  "$PY" - "$@" <<'EOF'
import json, subprocess, sys
build, name, old, new = sys.argv[1:5]
d = json.loads(subprocess.run(["ctest", "--test-dir", build, "--show-only=json-v1"], check=True,
                              capture_output=True, text=True).stdout)
for t in d["tests"]:
    if t["name"] == name:
        wd = next((p["value"] for p in t.get("properties", []) if p["name"] == "WORKING_DIRECTORY"), build)
        sys.stdout.write("\0".join([wd] + [a.replace(old, new) for a in t["command"]]) + "\0")
        sys.exit(0)
sys.exit("no test " + name + " in " + build)
EOF
}
run_ctest() {  # run_ctest SECTION BUILD_DIR TEST OLD NEW OUTFILE: runs a registered test's command
  local sec=$1 b=$2 name=$3 old=$4 new=$5 out=$6 cmd
  mapfile -d '' -t cmd < <(ctest_command "$b" "$name" "$old" "$new")
  [ ${#cmd[@]} -gt 1 ] || { echo "no test $name" > "$WORK/$sec/failed.txt"; return 1; }
  local wd=${cmd[0]}
  echo "ctest --test-dir $(show "$b") -R '^$name\$'  (its command, output in $(show "$new"))" >> "$WORK/$sec/commands.txt"
  echo "measure.sh[$sec]: test $name" >&2
  local rc=0
  (cd "$wd" && "${cmd[@]:1}") > "$out" 2>&1 || rc=$?
  echo "$rc" > "$out.rc"
  return 0
}
skip_quick() { echo "skipped in --quick" > "$WORK/$1/skipped.txt"; }

# ---- the measurements: measure_<section> fills $WORK/<section>/
measure_sim() {
  build_host bench_sim aslip
  need "$BENCH/bench_sim" "$BIN/aslip"
  local t=1 reps=5 n=200000
  [ $QUICK -eq 0 ] || { t=0.05; reps=1; n=20000; }
  run sim "$WORK/sim/bench_sim.json" "$BENCH/bench_sim" --benchmark_min_time=$t --benchmark_repetitions=$reps \
    --benchmark_format=json
  # A uniform sample of the state-action box (docs/model.md §2), through the simulator.
  "$PY" -c 'import random, sys
r = random.Random(1); w = sys.stdout.write
w("y,xd,alpha,dL\n")
for _ in range(int(sys.argv[1])):
    w("%.9f,%.9f,%.9f,%.9f\n" % (r.uniform(0.8, 1.2), r.uniform(-1, 1), r.uniform(-0.6, 0.6), r.uniform(-0.05, 0.15)))
' "$n" > "$WORK/sim/uniform.csv"
  echo "# $n pairs (y, xd, alpha, dL) uniform in the box, Python's random.Random(1), into uniform.csv; then" >> "$WORK/sim/commands.txt"
  run sim "$WORK/sim/uniform_steps.csv" "$BIN/aslip" step --threads 2 < "$WORK/sim/uniform.csv"
  sed -i '$s|$| < '"$(show "$WORK/sim/uniform.csv")"'|' "$WORK/sim/commands.txt"
}

measure_models() {
  # The figures of the committed models come from the report of the run that made them: reuse
  # one whose provenance matches the committed headers, else train.
  local hdr=firmware/models/fmp/models/return_map.hpp f
  for f in out/models/report.json out/models-full/report.json; do
    if [ -f "$f" ] && "$PY" "$FMT" models-match "$f" "$hdr" firmware/models/fmp/models/failure_margin.hpp; then
      cp "$f" "$WORK/models/report.json"
      echo "$f" > "$WORK/models/reused.txt"
      echo "$(show "$BIN/build_models") --config full --seed 1 --out $(dirname "$f")   # not run: its report is reused" >> "$WORK/models/commands.txt"
      return 0
    fi
  done
  build_host build_models
  need "$BIN/build_models"
  local dir=out/models-$MODELS_CONFIG
  [ $QUICK -eq 0 ] || dir=$WORK/models/run
  run models "$WORK/models/build_models.txt" "$BIN/build_models" --config "$MODELS_CONFIG" --seed 1 --out "$dir" --quiet
  cp "$dir/report.json" "$WORK/models/report.json"
  echo "$dir/report.json" > "$WORK/models/trained.txt"
}

measure_table1() {
  build_host evaluate
  need "$BIN/evaluate"
  local n=1000
  [ $QUICK -eq 0 ] || n=100
  run table1 "$WORK/table1/evaluate.txt" "$BIN/evaluate" --tasks $n --seed 1 --out "$WORK/table1/eval" --plot off --quiet
  run table1 "$WORK/table1/evaluate-goal-box.txt" "$BIN/evaluate" --tasks $n --seed 1 --goal-tolerance 0.005,0.01 \
    --out "$WORK/table1/eval-goal-box" --plot off --quiet
}

measure_ipopt() {
  [ $QUICK -eq 0 ] || { skip_quick ipopt; return 0; }
  build_host evaluate
  need "$BIN/evaluate"
  local rc=0
  run ipopt "$WORK/ipopt/evaluate.txt" "$BIN/evaluate" --tasks 100 --seed 1 --solver both --closed-loop off \
    --ground-truth off --plot off --out "$WORK/ipopt/eval" --quiet || rc=$?
  if [ $rc -eq 64 ] && grep -q "has no Ipopt" "$WORK/ipopt/evaluate.txt.err"; then
    echo "this build has no Ipopt (FMP_WITH_IPOPT=OFF or Ipopt not found)" > "$WORK/ipopt/unavailable.txt"
    return 0
  fi
  [ $rc -eq 0 ] || return $rc
  pkg-config --modversion ipopt > "$WORK/ipopt/version.txt" 2>/dev/null || true
}

measure_hs() {
  build_host test_sqp
  need "$BUILD/tests/sqp/test_sqp"
  # The tallies are the figures; the test's own pass/fail verdict is reported beside them.
  local rc=0
  run hs "$WORK/hs/test_sqp.txt" "$BUILD/tests/sqp/test_sqp" "[hs]" || rc=$?
  echo "$rc" > "$WORK/hs/rc.txt"
}

measure_planner() {
  build_host bench_planner bench_mlp bench_mlp_avx2
  need "$BENCH/bench_planner" "$BENCH/bench_mlp"
  local t=2 tm=0.5 reps=3
  [ $QUICK -eq 0 ] || { t=0.02; tm=0.01; reps=1; }
  run planner "$WORK/planner/bench_planner.txt" "$BENCH/bench_planner" --benchmark_min_time=$t \
    --benchmark_out="$WORK/planner/bench_planner.json" --benchmark_out_format=json
  run planner "$WORK/planner/bench_mlp.json" "$BENCH/bench_mlp" --benchmark_filter=/tanh/ \
    --benchmark_min_time=$tm --benchmark_repetitions=$reps --benchmark_format=json
  if [ -x "$BENCH/bench_mlp_avx2" ] && grep -qw avx2 /proc/cpuinfo && grep -qw fma /proc/cpuinfo; then
    run planner "$WORK/planner/bench_mlp_avx2.json" "$BENCH/bench_mlp_avx2" --benchmark_filter=/tanh/ \
      --benchmark_min_time=$tm --benchmark_repetitions=$reps --benchmark_format=json
  fi
}

measure_qp() {
  build_host bench_qp
  need "$BENCH/bench_qp"
  local t=0.5 reps=5
  [ $QUICK -eq 0 ] || { t=0.02; reps=1; }
  run qp "$WORK/qp/bench_qp.json" "$BENCH/bench_qp" --benchmark_min_time=$t --benchmark_repetitions=$reps \
    --benchmark_format=json
}

measure_qppeers() {
  [ $QUICK -eq 0 ] || { skip_quick qppeers; return 0; }
  local e=${FMP_EIQUADPROG_SOURCE_DIR:-} q=${FMP_DAQP_SOURCE_DIR:-} b=build/qp-peers v
  if [ -z "$e" ] || [ -z "$q" ]; then
    echo "FMP_EIQUADPROG_SOURCE_DIR and FMP_DAQP_SOURCE_DIR (source checkouts of eiquadprog and DAQP) are not set" \
      > "$WORK/qppeers/unavailable.txt"
    return 0
  fi
  for v in "$e" "$q"; do
    git -C "$v" describe --always --dirty 2>/dev/null || git -C "$v" rev-parse --short HEAD 2>/dev/null || echo "no git"
  done > "$WORK/qppeers/versions.txt"
  if [ $DO_BUILD -eq 1 ]; then
    run qppeers "$WORK/qppeers/configure.txt" cmake -S . -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DFMP_EIQUADPROG_SOURCE_DIR="$e" -DFMP_DAQP_SOURCE_DIR="$q"
    run qppeers "$WORK/qppeers/build.txt" cmake --build "$b" -j"$JOBS" \
      --target bench_qp_peers bench_qp_peers_scalar bench_qp_peers_avx2
  fi
  for v in "" _scalar _avx2; do
    need "$root/$b/benchmarks/bench_qp_peers$v"
    run qppeers "$WORK/qppeers/peers$v.txt" "$root/$b/benchmarks/bench_qp_peers$v"
  done
}

measure_m7() {
  [ $QUICK -eq 0 ] || { skip_quick m7; return 0; }
  local b=build/cortex-m7
  if ! command -v arm-none-eabi-g++ > /dev/null || ! command -v qemu-system-arm > /dev/null; then
    echo "no arm-none-eabi-g++ or qemu-system-arm (scripts/install-deps.sh installs them)" > "$WORK/m7/unavailable.txt"
    return 0
  fi
  if [ $DO_BUILD -eq 1 ]; then
    [ -f "$b/CMakeCache.txt" ] || cmake --preset cortex-m7 > /dev/null
    echo "cmake --build --preset cortex-m7 --target fmp_planner_image fmp_selftest fmp_node_image" >> "$WORK/m7/commands.txt"
    cmake --build --preset cortex-m7 -j"$JOBS" --target fmp_planner_image fmp_selftest fmp_node_image >&2
  fi
  { arm-none-eabi-g++ --version | head -1; } > "$WORK/m7/compiler.txt" 2>/dev/null || true
  [ -f "$b/CTestTestfile.cmake" ] || { echo "$b is not configured" > "$WORK/m7/failed.txt"; return 1; }
  local t
  for t in cortex_m7.planner_image.icount cortex_m7.selftest.icount cortex_m7.planner_image.size \
           cortex_m7.planner_image.deadline cortex_m7.node_image cortex_m7.node_image.icount \
           cortex_m7.node_image.size; do
    run_ctest m7 "$b" "$t" "$root/$b/tests/cross" "$WORK/m7" "$WORK/m7/$t.txt"
  done
}

measure_hil() {
  [ $QUICK -eq 0 ] || { skip_quick hil; return 0; }
  build_host planner_node hil_plant candump_decode
  need "$BIN/planner_node" "$BIN/hil_plant" "$BIN/candump_decode"
  local b=$BUILD t
  [[ $b == /* ]] || b=$root/$b
  for t in hil_closed_loop_margin hil_closed_loop_nomargin hil_faults; do
    run_ctest hil "$b" "$t" "$b/tests/hil/out" "$WORK/hil/out" "$WORK/hil/$t.txt"
  done
  export FMP_BUILD_DIR=$b
  run hil "$WORK/hil/hil-bench.txt" bash scripts/hil-bench.sh "$WORK/hil/bench"
}

measure_robots() {
  # The second robot's whole chain (scripts/robot-chain.sh) in the default model configuration.
  [ $QUICK -eq 0 ] || { skip_quick robots; return 0; }
  build_host build_models
  need "$BIN/build_models"
  local b=$BUILD
  [[ $b == /* ]] || b=$root/$b
  run robots "$WORK/robots/chain.txt" bash scripts/robot-chain.sh robots/small-hopper.json "$WORK/robots/small-hopper" \
    --config default --tasks 1000 --hil-steps 3000 --host-build "$b"
}

measure_suite() {
  # The whole suite, as the README's second command runs it, with a timestamp on every line.
  echo "bash scripts/test.sh" >> "$WORK/suite/commands.txt"
  local rc=0
  bash scripts/test.sh 2>&1 | while IFS= read -r line; do printf '%s %s\n' "$(date +%s)" "$line"; done \
    > "$WORK/suite/test.log" || rc=$?
  echo "$rc" > "$WORK/suite/rc.txt"
}

# ---- run the selected sections
failed=()
for sec in "${SECTIONS[@]}"; do
  rm -rf "${WORK:?}/$sec"
  mkdir -p "$WORK/$sec"
  : > "$WORK/$sec/commands.txt"
  cut -d' ' -f1 /proc/loadavg > "$WORK/$sec/load.txt"
  start=$(date +%s)
  set +e
  ( set -euo pipefail; "measure_$sec" )
  rc=$?
  set -e
  echo $(( $(date +%s) - start )) > "$WORK/$sec/seconds.txt"
  if [ $rc -ne 0 ]; then
    [ -f "$WORK/$sec/failed.txt" ] || echo "a command failed (exit $rc); its output is in $(show "$WORK/$sec")" > "$WORK/$sec/failed.txt"
  fi
  if ! "$PY" "$FMT" section "$sec" "$WORK/$sec" > "$WORK/$sec.md" 2> "$WORK/$sec.fmt.err"; then
    echo "the outputs could not be read: $(tail -1 "$WORK/$sec.fmt.err")" > "$WORK/$sec/failed.txt"
    "$PY" "$FMT" section "$sec" "$WORK/$sec" > "$WORK/$sec.md"
  fi
  if [ -f "$WORK/$sec/failed.txt" ]; then failed+=("$sec"); echo "measure.sh[$sec]: FAILED: $(cat "$WORK/$sec/failed.txt")" >&2; fi
  echo "measure.sh[$sec]: $(cat "$WORK/$sec/seconds.txt") s" >&2
done

M_LOAD_END=$(cut -d' ' -f1-3 /proc/loadavg)
export M_LOAD_END
mkdir -p "$(dirname "$OUT")"
"$PY" "$FMT" assemble "$OUT" "$WORK" "${SECTIONS[*]}" "${ALL_SECTIONS[*]}" > "$WORK/results.md"
cp "$WORK/results.md" "$OUT"
echo "measure.sh: wrote $OUT (sections: ${SECTIONS[*]})" >&2
if [ ${#failed[@]} -gt 0 ]; then echo "measure.sh: failed sections: ${failed[*]}" >&2; exit 1; fi
exit 0
}

# ---- the formatter: Python, because it reads JSON and CSV and formats tables
write_formatter() {
cat > "$1" <<'PYEOF'
import csv, glob, json, os, re, statistics, sys
from collections import Counter, defaultdict

E = os.environ
TITLES = {
    "sim": "Simulator",
    "models": "Learned models",
    "table1": "Planner, Table I",
    "ipopt": "SQP against Ipopt on the planning problem",
    "hs": "SQP on the Hock-Schittkowski set",
    "planner": "Planner speed on the host",
    "qp": "QP and SQP solve times on the host",
    "qppeers": "The QP beside eiquadprog and DAQP",
    "m7": "Cortex-M7",
    "hil": "Hardware in the loop",
    "robots": "A second robot",
    "suite": "The test suite",
}
MARK = "<!-- measure.sh section: %s -->"


def read(path, default=None):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        if default is None:
            raise
        return default


def machine():
    return "%s, %s, %s CPUs, %s" % (E["M_ARCH"], E["M_CPU"], E["M_NPROC"], E["M_COMPILER"])


def stamp(d, host_build=True):
    s = "_Measured: commit `%s`, %s, %s" % (E["M_COMMIT"], E["M_DATE"], machine())
    cross = read(os.path.join(d, "compiler.txt"), "").strip()
    if cross:
        s += "; cross build `build/cortex-m7`, %s" % cross
    elif host_build:
        s += "; host build `%s`, %s" % (E["M_BUILD"].replace(E["M_REPO"] + "/", ""), E["M_FLAVOUR"])
    load = read(os.path.join(d, "load.txt"), "").strip()
    if load:
        s += "; load average %s at the start" % load
    if E.get("M_QUICK") == "1":
        s += "; **--quick** (small counts, not the reference figures)"
    return s + "._"


def commands(d):
    lines = [l for l in read(os.path.join(d, "commands.txt"), "").splitlines() if l.strip()]
    lines = [l.replace(E["M_REPO"] + "/", "") for l in lines]
    if not lines:
        return ""
    return "Commands (the section took %s s, builds included):\n```\n%s\n```\n" % (
        read(os.path.join(d, "seconds.txt"), "?").strip(), "\n".join(lines))


def sig(x):
    """About two significant digits: 0.72, 4.8, 12, 117."""
    return "%.2f" % x if x < 1 else "%.1f" % x if x < 10 else "%.0f" % x


def us(v):
    """A time in microseconds, in µs or ms."""
    return sig(v / 1000) + " ms" if v >= 1000 else sig(v) + " µs"


def us_range(a, b):
    """A range of times: 1.2–1.6 ms, 308–1923 ms, 950 µs–1.2 ms."""
    x, y = us(a), us(b)
    return "%s–%s" % (x.split()[0], y) if x.split()[1] == y.split()[1] else "%s–%s" % (x, y)


def reps_text(n):
    return "median of %d repetitions" % n if n > 1 else "one run"


def pct(x, digits=1):
    return ("%%.%df" % digits) % x


def bench(path):
    """Google Benchmark JSON: {name: entry}, the median aggregate when there are repetitions."""
    d = json.loads(read(path))
    runs, med = {}, {}
    for b in d["benchmarks"]:
        if b.get("error_occurred"):
            continue
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                med[b["run_name"]] = b
        else:
            runs.setdefault(b["run_name"], b)
    runs.update(med)
    return runs


def ns(b):
    f = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b.get("time_unit", "ns")]
    return b["cpu_time"] * f  # microseconds


# ---------------------------------------------------------------- sections
def sec_sim(d):
    b = bench(os.path.join(d, "bench_sim.json"))
    reps = max([v.get("repetitions", 1) for v in b.values()] + [1])
    o = ["One apex-to-apex step of the simulator (DOP853 stance, exact events) on 1024 valid samples of "
         "the box, CPU time per step (%s), at the default tolerance and, as baselines in the same run, "
         "at the spec's minimum accuracy and at a tenfold tighter one. The target is a median of at most "
         "10 µs per step on one core.\n" % reps_text(reps),
         "| tolerance (relative, absolute) | CPU time per step | DOP853 steps per step |", "|---|---|---|"]
    for name, tol in (("BM_StepValid_Default", "default (1e-10, 1e-11)"), ("BM_StepValid_Tol1e9", "1e-9, 1e-10"),
                      ("BM_StepValid_Tol1e11", "1e-11, 1e-12")):
        if name in b:
            o.append("| %s | %s | %.1f |" % (tol, us(ns(b[name])), b[name].get("rk_steps", float("nan"))))
    rows = list(csv.DictReader(open(os.path.join(d, "uniform_steps.csv"))))
    c = Counter(r["status"] for r in rows)
    o += ["", "Outcomes of %s pairs drawn uniformly from the state-action box (`aslip step`):\n" % format(len(rows), ","),
          "| outcome | share % |", "|---|---|"]
    for k, v in sorted(c.items(), key=lambda kv: -kv[1]):
        o.append("| %s | %.1f |" % (k, 100.0 * v / len(rows)))
    o += ["", "The simulator's accuracy is a test, not a figure: `tests/sim` (\"accuracy: ...\") requires event "
          "times within 1e-9 of a 1e-13 reference and apex values that move by less than 1e-8 when the "
          "tolerance is tightened tenfold."]
    return "\n".join(o) + "\n"


def header_provenance(path):
    p = {}
    for line in read(path).splitlines():
        m = re.match(r"//\s+(\w+) = (.*)$", line)
        if m:
            p[m.group(1)] = m.group(2).strip()
        if line.startswith("#pragma"):
            break
    return p


def same_header(a, b):
    """The generated headers are equal apart from the project version they were made with."""
    keep = lambda t: [l for l in t.splitlines() if "project_version" not in l]
    return keep(read(a)) == keep(read(b))


def models_match(report, *headers):
    """The report's provenance is that of the committed headers; when the run's own headers are next to
    it (build_models writes DIR/headers), they must also be the committed ones, weights included."""
    r = json.loads(read(report))
    for h in headers:
        mine = os.path.join(os.path.dirname(report), "headers", "fmp", "models", os.path.basename(h))
        if os.path.exists(mine) and not same_header(mine, h):
            return False
        p = header_provenance(h)
        if p.get("data_hash", "").split(":")[-1] != r.get("data_hash"):
            return False
        # P learns from the samples before the planner-driven ones, M from all of them.
        counts = {str(r.get("samples")), str(r.get("samples", 0) - r.get("planner_driven_samples", 0))}
        if str(r.get("seed")) != p.get("seed") or p.get("samples", "").split(" ")[0] not in counts:
            return False
        if "'%s'" % r.get("configuration") not in p.get("pipeline", ""):
            return False
    return True


def sec_models(d):
    r = json.loads(read(os.path.join(d, "report.json")))
    reused = read(os.path.join(d, "reused.txt"), "").strip()
    src = read(os.path.join(d, "trained.txt"), "").strip() or os.path.join(d, "report.json")
    committed = models_match(src, "firmware/models/fmp/models/return_map.hpp",
                             "firmware/models/fmp/models/failure_margin.hpp")
    o = []
    if reused:
        weights = os.path.exists(os.path.join(os.path.dirname(reused), "headers", "fmp", "models", "return_map.hpp"))
        o.append("From the report `%s`, written %s: its configuration, seed, sample count and data hash match the "
                 "committed headers in `firmware/models/fmp/models/`%s." %
                 (reused.replace("report.json", "report.md"), mtime(reused),
                  ", and the headers that run wrote are the committed ones, weights included" if weights else ""))
    elif committed:
        o.append("Trained by this run; its data hash matches the committed headers, so these are the "
                 "committed models' figures.")
    else:
        o.append("**Not the committed models**: no report of them was found, so this run trained the `%s` "
                 "configuration. The committed models come from `build_models --config full --seed 1`." %
                 r.get("configuration"))
    rm, m = r["return_map"], r["margin"]
    t = rm["fresh_test"]
    o += ["",
          "- Data: %s samples (%s uniform, %s on the failure boundary%s), configuration `%s`, seed %s, data hash `%s`." %
          (format(r["samples"], ","), format(r["uniform_samples"], ","), format(r["boundary_samples"], ","),
           (", %s from planner-driven aggregation" % format(r["planner_driven_samples"], ","))
           if r.get("planner_driven_samples") else "",
           r["configuration"], r["seed"], r["data_hash"]),
          "- Return map P (%s) on %s fresh valid samples: weighted RMS %.4f (RMS dx %.4f, y' %.4f, xd' %.4f); "
          "weighted error per sample median %.4f, 99th percentile %.4f." %
          (rm["activation"], format(t["samples"], ","), t["weighted_rms_total"], t["rms"][0], t["rms"][1], t["rms"][2],
           rm["weighted_error_p50_p90_p99"][0], rm["weighted_error_p50_p90_p99"][2])]
    ch = m["chosen"]
    at05 = next((q for q in m["curve"] if abs(q["epsilon"] - 0.05) < 1e-9), None)
    line = ("- Failure margin M (%s) on fresh uniform samples: precision %.1f %% and inclusion %.1f %% at the "
            "chosen threshold ε = %g (the smallest with precision ≥ 99 %%)" %
            (m["activation"], 100 * ch["precision"], 100 * ch["inclusion"], ch["epsilon"]))
    if at05:
        line += "; at ε = 0.05: precision %.1f %%, inclusion %.1f %%" % (100 * at05["precision"], 100 * at05["inclusion"])
    o.append(line + ". The paper reports 97 % / 59 % at ε = 0.05.")
    agg = r.get("aggregation")
    if agg and agg.get("per_round"):
        o.append("- Planner-driven aggregation, %d rounds at ε = %g; per round (0 = before it), on %d held-out "
                 "N = 4 tasks at ε = 0.01, solved / invalid plans: %s." %
                 (agg["rounds"], agg["epsilon"], agg["per_round"][0]["heldout_tasks"],
                  ", ".join("%d / %d" % (q["heldout_solved"], q["heldout_invalid"]) for q in agg["per_round"])))
    cal = r.get("calibration")
    if cal:
        o.append("- Margin threshold calibrated on those held-out plans: `planner_epsilon` = %g (invalid plans in "
                 "at most %g %% of each objective's tasks); invalid plans per ε: %s." %
                 (cal["planner_epsilon"], 100 * cal["max_invalid"],
                  ", ".join("%g: %d" % (e["epsilon"], e["invalid"]) for e in cal["sweep"])))
    o.append("- Pipeline time %.0f s." % r["seconds"])
    return "\n".join(o) + "\n"


def mtime(path):
    import time
    return time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(os.path.getmtime(path)))


CELLS = [(3, "state"), (3, "none"), (4, "state"), (4, "none")]


def row_name(n, o):
    return "%d steps, %s" % (n, "state objective" if o == "state" else "no objective")


def short(n, o, margin):
    return "N%d, %s, %s" % (n, o, "margin" if margin else "no margin")


def eval_cells(d, solver="sqp", sub="eval"):
    s = json.loads(read(os.path.join(d, sub, "summary.json")))
    return s, {(c["horizon"], c["objective"], c["margin"]): c for c in s["cells"] if c["solver"] == solver}


def iiv(c):
    return "%.1f / %.1f / %.1f" % (c["infeasible_pct"], c["invalid_pct"], c["valid_pct"])


def sec_table1(d):
    s, cells = eval_cells(d)
    t1 = read(os.path.join(d, "eval", "table1.md"), "")
    m = re.search(r"The search took ([0-9.]+) s", t1)
    o = ["`evaluate` on %d seeded tasks (seed %d): default ε = %g, double, the exact-Hessian SQP with one restart, "
         "every plan judged by the true simulator, %d worker threads; the solves, their judgement and the closed "
         "loops took %.0f s of wall time. Each cell is "
         "declared infeasible / invalid / valid %%, then the median solve time. The paper's columns are its "
         "Table I as published (a fixed reference, `host_tools/eval`), with its mean solve time. A valid share in "
         "bold beats the paper's. How the tasks are drawn and how the closed loop runs: `docs/design-notes.md`, "
         "\"The evaluation's tasks and its closed loop\".\n" %
         (s["tasks"], s["seed"], s["epsilon"], s["threads"], s["wall_seconds"]),
         "| horizon, objective | margin | no margin | paper, margin | paper, no margin |", "|---|---|---|---|---|"]

    def paper(c):
        p = c["paper"]
        return "%.1f / %.1f / %.1f, %s (mean)" % (p["infeasible_pct"], p["invalid_pct"], p["valid_pct"],
                                                   us(p["mean_s"] * 1e6))

    for n, ob in CELLS:
        cm, cn = cells[(n, ob, True)], cells[(n, ob, False)]
        v = "%.1f" % cm["valid_pct"]
        if cm["valid_pct"] > cm["paper"]["valid_pct"]:
            v = "**%s**" % v
        o.append("| %s | %.1f / %.1f / %s, %s | %s, %s | %s | %s |" %
                 (row_name(n, ob), cm["infeasible_pct"], cm["invalid_pct"], v, us(cm["solve_ms"]["median"] * 1e3),
                  iiv(cn), us(cn["solve_ms"]["median"] * 1e3), paper(cm), paper(cn)))
    mc = [cells[(n, ob, True)] for n, ob in CELLS]
    o += ["",
          "- 99th-percentile solve times in the margin cells (in the rows' order): %s (the planner benchmark "
          "below is the speed figure)." % " / ".join(us(c["solve_ms"]["p99"] * 1e3) for c in mc),
          "- Margin-constrained plans that fail in the simulator: %.1f–%.1f %% (the paper: %.1f–%.1f %%)." %
          (min(c["invalid_pct"] for c in mc), max(c["invalid_pct"] for c in mc),
           min(c["paper"]["invalid_pct"] for c in mc), max(c["paper"]["invalid_pct"] for c in mc)),
          "- Valid plans against the paper, margin cells: %s points." %
          " / ".join("%+.1f" % (c["valid_pct"] - c["paper"]["valid_pct"]) for c in mc)]
    if any("closed_loop" in c for c in cells.values()):
        o += ["", "Closed loop, same run: each task executed hop by hop in the true simulator with a shrinking "
              "horizon (plan N − k hops from the true apex at hop k, execute the first action). When a replan "
              "fails under way, the hop does what the planner node does: the next action of the last plan that "
              "solved if its learned margin at the true apex is at least ε (the node's `fallback_epsilon`) and its "
              "predicted apex stays in the box, else the node's max-margin action; the no-margin cells take the "
              "last plan's action unchecked. Reached = within |Δy| ≤ 0.01, |Δẋ| ≤ 0.02 by hop N (+2 hops at "
              "horizon 1).\n",
              "| cell | reached % | fell % | gave up % | missed % | open-loop valid % | previous-plan hops | max-margin hops |",
              "|---|---|---|---|---|---|---|---|"]
        for margin in (True, False):
            for n, ob in CELLS:
                c = cells[(n, ob, margin)]
                L = c.get("closed_loop")
                if not L:
                    continue
                k = max(L["tasks"], 1)
                o.append("| %s | %.1f | %.1f | %.1f | %.1f | %.1f | %d | %d |" %
                         (short(n, ob, margin), 100.0 * L["reached"] / k, 100.0 * L["fell"] / k,
                          100.0 * L["gave_up"] / k, 100.0 * L["missed"] / k, c["valid_pct"], L["previous_plan_hops"],
                          L.get("max_margin_hops", 0)))
    if any("ground_truth" in c for c in cells.values()):
        feas = {}
        for n in (3, 4):
            g = cells[(n, "state", True)]["ground_truth"]
            feas[n] = 100.0 * g["truly_feasible"] / max(g["tasks"], 1)
        o += ["", "Against the ground truth, same tasks: the simulator-only search of `feasibility` decided each task "
              "for N = 3 and 4%s. Truly feasible: %.1f %% of the tasks at N = 3, %.1f %% at N = 4. The lost feasible "
              "tasks are counted by cause (`eval::classify_loss`): the learned margin rules out the search's "
              "witness (margin); the learned return map, rolled out with the witness's actions, misses the goal "
              "(return map); the models admit the witness and the SQP still declared the task infeasible (local); "
              "the plan fails in the simulator (invalid).\n" %
              ((" in %.0f s" % float(m.group(1))) if m else "", feas[3], feas[4]),
              "| cell | valid ÷ feasible % | closed-loop reached ÷ feasible % | lost: margin | return map | local "
              "| invalid | valid, no witness |", "|---|---|---|---|---|---|---|---|"]
        share = []
        for margin in (True, False):
            for n, ob in CELLS:
                c = cells[(n, ob, margin)]
                g = c["ground_truth"]
                f = max(g["truly_feasible"], 1)
                lost = g["lost"]
                o.append("| %s | %.1f | %s | %s | %d | %d | %d | %d |" %
                         (short(n, ob, margin), 100.0 * g["valid_and_feasible"] / f,
                          ("%.1f" % (100.0 * g["reached_and_feasible"] / f)) if "closed_loop" in c else "–",
                          lost["margin"] if margin else "–", lost["return_map"], lost["local"], lost["invalid"],
                          g["valid_without_witness"]))
                tot = sum(lost.values())
                if margin and tot:
                    share.append(100.0 * lost["margin"] / tot)
        if share:
            o.append("\n- In the margin cells, %.0f–%.0f %% of the lost feasible tasks are the margin's "
                     "conservatism." % (min(share), max(share)))
        verdicts = defaultdict(dict)
        path = os.path.join(d, "eval", "tasks.csv")
        if os.path.exists(path):
            for r in csv.DictReader(open(path)):
                if r.get("truth"):
                    verdicts[int(r["horizon"])][r["task"]] = r["truth"]
        for n in sorted(verdicts):
            c = Counter(verdicts[n].values())
            k = max(sum(c.values()), 1)
            o.append("- Ground-truth verdicts at N = %d: %s." %
                     (n, ", ".join("%s %.1f %%" % (v, 100.0 * c[v] / k) for v in
                                   ("feasible", "below_touchdown_height", "no_valid_first_action", "not_found")
                                   if v in c)))
        o.append("- Only `feasible` carries a witness; the other verdicts can be wrong in one direction (a task "
                 "called infeasible may be feasible): `docs/design-notes.md`, \"The ground truth\".")
    if os.path.exists(os.path.join(d, "eval-goal-box", "summary.json")):
        o += sec_table1_goal_box(d, cells)
    return "\n".join(o) + "\n"


def sec_table1_goal_box(d, exact):
    s, box = eval_cells(d, sub="eval-goal-box")
    tol = s.get("goal_tolerance", [0, 0])
    o = ["", "The goal box, same tasks (`evaluate --goal-tolerance %g,%g`): `GoalMode::box` planners plan to the "
         "exact goal first and, when that is declared infeasible, to an end within ±%g, ±%g of it "
         "(`docs/design-notes.md`, \"The goal box\"). Margin cells, exact goal → goal box:\n" %
         (tol[0], tol[1], tol[0], tol[1]),
         "| cell | valid % | invalid % | valid ÷ feasible % | closed-loop reached ÷ feasible % | closed-loop fell % "
         "| closed-loop missed % | median / p99 solve |", "|---|---|---|---|---|---|---|---|"]

    def loop(c, key):
        L = c.get("closed_loop")
        return 100.0 * L[key] / max(L["tasks"], 1) if L else float("nan")

    def truth(c, key):
        g = c.get("ground_truth")
        return 100.0 * g[key] / max(g["truly_feasible"], 1) if g else float("nan")

    for n, ob in CELLS:
        e, b = exact[(n, ob, True)], box[(n, ob, True)]
        o.append("| %s | %.1f → %.1f | %.1f → %.1f | %.1f → %.1f | %.1f → %.1f | %.1f → %.1f | %.1f → %.1f "
                 "| %s / %s → %s / %s |" %
                 (short(n, ob, True), e["valid_pct"], b["valid_pct"], e["invalid_pct"], b["invalid_pct"],
                  truth(e, "valid_and_feasible"), truth(b, "valid_and_feasible"),
                  truth(e, "reached_and_feasible"), truth(b, "reached_and_feasible"),
                  loop(e, "fell"), loop(b, "fell"), loop(e, "missed"), loop(b, "missed"),
                  us(e["solve_ms"]["median"] * 1e3), us(e["solve_ms"]["p99"] * 1e3),
                  us(b["solve_ms"]["median"] * 1e3), us(b["solve_ms"]["p99"] * 1e3)))
    return o


def sec_ipopt(d):
    if os.path.exists(os.path.join(d, "unavailable.txt")):
        return "Not measured: %s.\n" % read(os.path.join(d, "unavailable.txt")).strip()
    s, sq = eval_cells(d, "sqp")
    _, ip = eval_cells(d, "ipopt")
    ver = read(os.path.join(d, "version.txt"), "").strip()
    ratio = s.get("median_time_ratio_ipopt_over_sqp", {})
    o = ["The same %d tasks (seed %d) in the same run, solved by the firmware SQP and by Ipopt%s (limited-memory "
         "Hessian, MUMPS) on the same networks with exact first derivatives and the same initial guess. "
         "Infeasible / invalid / valid %%, median solve time, ratio of the medians.\n" %
         (s["tasks"], s["seed"], (" " + ver) if ver else ""),
         "| cell | SQP | Ipopt | SQP median | Ipopt median | ratio |", "|---|---|---|---|---|---|"]
    for margin in (True, False):
        for n, ob in CELLS:
            a, b = sq[(n, ob, margin)], ip[(n, ob, margin)]
            o.append("| %s | %s | %s | %s | %s | %.0fx |" %
                     (short(n, ob, margin), iiv(a), iiv(b), us(a["solve_ms"]["median"] * 1e3),
                      us(b["solve_ms"]["median"] * 1e3), ratio.get(a["cell"], float("nan"))))
    mi = [ip[(n, ob, True)] for n, ob in CELLS]
    ms = [sq[(n, ob, True)] for n, ob in CELLS]
    o.append("\nIn the margin cells the mean solve time is %s for Ipopt and %s for the SQP; Ipopt stops at its "
             "iteration limit on %d–%d tasks per cell, which count as infeasible." %
             (us_range(min(c["solve_ms"]["mean"] for c in mi) * 1e3, max(c["solve_ms"]["mean"] for c in mi) * 1e3),
              us_range(min(c["solve_ms"]["mean"] for c in ms) * 1e3, max(c["solve_ms"]["mean"] for c in ms) * 1e3),
              min(c["iteration_limit"] for c in mi), max(c["iteration_limit"] for c in mi)))
    return "\n".join(o) + "\n"


def sec_hs(d):
    text = read(os.path.join(d, "test_sqp.txt"))
    tally = {}
    for m in re.finditer(r"^HS all (double|float) (bfgs|exact): (\d+) / (\d+) at the optimum, (\d+) solved points",
                         text, re.M):
        tally[(m.group(1), m.group(2))] = (int(m.group(3)), int(m.group(4)), int(m.group(5)))
    rc = read(os.path.join(d, "rc.txt"), "0").strip()
    if not tally:
        if rc != "0":
            raise RuntimeError("test_sqp exited %s without a tally" % rc)
        return ("Not measured: this build runs a reduced set (`FMP_HS_FULL_SET=OFF`); the `host` preset runs "
                "the whole set.\n")
    misses = defaultdict(list)
    for m in re.finditer(r"^(HS\d+)\s+(double|float)\s+(bfgs|exact)\s.*MISS\s*$", text, re.M):
        misses[(m.group(2), m.group(3))].append(m.group(1))
    n = next(iter(tally.values()))[1]
    o = ["The %d problems of the set from their standard starts, default settings, both Hessian modes. A problem "
         "counts when the solver ends at the published optimum (double: 1e-6, float: 1e-3, relative in f and "
         "absolute in the violation).\n" % n, "| | BFGS | exact Hessian |", "|---|---|---|"]
    for p in ("double", "float"):
        o.append("| %s | %s | %s |" % (p, *("%d / %d" % tally[(p, h)][:2] if (p, h) in tally else "–"
                                            for h in ("bfgs", "exact"))))
    runs = [(p, h) for p in ("double", "float") for h in ("bfgs", "exact") if (p, h) in tally]
    o.append("\n- Solved points that fail the test's independent second-order check (%s): %s." %
             (", ".join("%s %s" % (p, "BFGS" if h == "bfgs" else "exact") for p, h in runs),
              " / ".join(str(tally[k][2]) for k in runs)))
    for k in sorted(misses):
        o.append("- Misses, %s %s: %s." % (k[0], "BFGS" if k[1] == "bfgs" else "exact Hessian", ", ".join(misses[k])))
    o.append("- Why each miss happens: `docs/design-notes.md`, \"SQP on the Hock-Schittkowski set\".")
    if rc != "0":
        o.append("- **The test's own checks failed** on this tree (`test_sqp` exit status %s): the tallies above are "
                 "what it printed." % rc)
    return "\n".join(o) + "\n"


PLAN_VARIANTS = [
    ("margin:1/state_obj:1/exact:1/restart:1/newton:0", "state objective (the default)"),
    ("margin:1/state_obj:1/exact:1/restart:1/newton:2", "state objective, Newton cold guess"),
    ("margin:1/state_obj:1/exact:1/restart:0/newton:0", "state objective, restart off"),
    ("margin:1/state_obj:1/exact:0/restart:0/newton:0", "state objective, BFGS, restart off"),
    ("margin:1/state_obj:0/exact:1/restart:1/newton:0", "no objective"),
    ("margin:1/state_obj:0/exact:1/restart:1/newton:2", "no objective, Newton cold guess"),
    ("margin:1/state_obj:0/exact:1/restart:0/newton:0", "no objective, restart off"),
    ("margin:1/state_obj:0/exact:0/restart:0/newton:0", "no objective, BFGS, restart off"),
    ("margin:0/state_obj:1/exact:1/restart:0/newton:0", "no margin, state objective, restart off"),
]


def sec_planner(d):
    b = bench(os.path.join(d, "bench_planner.json"))
    first = read(os.path.join(d, "bench_planner.txt"), "").splitlines()
    sizes = dict(re.findall(r"<(\w+,\s*\d)> = (\d+)", first[0].replace("FootstepPlanner<", "<"))) if first else {}
    combos = [("double", 3), ("double", 4), ("float", 3), ("float", 4)]

    def cell(name):
        e = b.get(name)
        if not e or "median_us" not in e:
            return "–"
        p99 = us(e["p99_us"])
        if e["p99_us"] <= 2000:
            p99 = "**%s**" % p99
        return "%s / %s" % (us(e["median_us"]), p99)

    o = ["`bench_planner`: cold solves of 200 seeded random tasks (start and goal uniform in the state box), "
         "cycled; each benchmark iteration is one solve. Per-solve median / 99th percentile; a 99th percentile in "
         "bold is within the 2 ms target. Solved: the share of the solves that end solved, at N = 4 in double "
         "(random tasks: many have no solution).\n",
         "| variant (margin on unless said) | solved % | double, N = 3 | double, N = 4 | float, N = 3 | float, N = 4 |",
         "|---|---|---|---|---|---|"]
    for key, label in PLAN_VARIANTS:
        e4 = b.get("BM_plan<double, 4>/" + key, {})
        o.append("| %s | %s | %s |" % (label, ("%.1f" % e4["solved_pct"]) if "solved_pct" in e4 else "–",
                                       " | ".join(cell("BM_plan<%s, %d>/%s" % (s, n, key)) for s, n in combos)))
    e4 = b.get("BM_replan<double, 4>", {})
    o.append("| warm replan from the planned s_1 (`BM_replan`) | %s | %s |" %
             (("%.1f" % e4["solved_pct"]) if "solved_pct" in e4 else "–",
              " | ".join(cell("BM_replan<%s, %d>" % (s, n)) for s, n in combos)))
    if sizes:
        o.append("\n- The planner holds all its state: sizeof(FootstepPlanner) is %s." %
                 ", ".join("%s B for <%s>" % (format(int(v), ","), k.replace(",", ", ")) for k, v in sizes.items()))
    o.append("- A warm replan that does not solve within 20 iterations, or is declared infeasible, is solved again "
             "cold; the replan row includes those.")
    mlp = {}
    for f, flav in (("bench_mlp.json", "portable"), ("bench_mlp_avx2.json", "x86-64-v3")):
        p = os.path.join(d, f)
        if os.path.exists(p):
            mlp[flav] = bench(p)
    if mlp:
        flavs = list(mlp)
        o += ["", "The networks (`bench_mlp`, tanh 4-64-64, the committed shape; CPU time per call, %s): the "
              "portable build and, where the CPU has AVX2 and FMA, the same code built with `-march=x86-64-v3` "
              "(`bench_mlp_avx2`, what the `host-v3` preset builds).\n" %
              reps_text(max(v.get("repetitions", 1) for v in mlp[flavs[0]].values())),
              "| network, pass | " + " | ".join("double, %s | float, %s" % (f, f) for f in flavs) + " |",
              "|---|" + "---|---|" * len(flavs)]
        for net, nname in (("return_map", "return map P"), ("margin", "margin M")):
            for ps, pname in (("forward", "forward"), ("jacobian", "+ Jacobian"), ("hessian", "+ Jacobian + Hessian")):
                cells = []
                for f in flavs:
                    for s in ("double", "float"):
                        e = mlp[f].get("%s/%s/tanh/%s" % (net, s, ps))
                        cells.append(us(ns(e)) if e else "–")
                o.append("| %s, %s | %s |" % (nname, pname, " | ".join(cells)))
    return "\n".join(o) + "\n"


def sec_qp(d):
    b = bench(os.path.join(d, "bench_qp.json"))
    raw = json.loads(read(os.path.join(d, "bench_qp.json")))
    cv = {x["run_name"]: x for x in raw["benchmarks"] if x.get("aggregate_name") == "cv"}
    names = [("BM_PlannerQp<double>", "QP of the N = 4 planner's size, cold, double"),
             ("BM_PlannerQp<float>", "the same, float"),
             ("BM_PlannerQpWarm<double>", "the same, warm-started from its active set, double"),
             ("BM_PlannerQpWarm<float>", "the same, warm, float"),
             ("BM_SqpHs<double, hs::HS71>", "SQP on HS71, double"),
             ("BM_SqpHs<float, hs::HS71>", "SQP on HS71, float"),
             ("BM_SqpHs<double, hs::HS100>", "SQP on HS100, double")]
    reps = max([v.get("repetitions", 1) for v in b.values()] + [1])
    o = ["`bench_qp`: the dense QP solver on a seeded, strictly convex QP with the N = 4 planner's dimensions (12 "
         "variables, 10 equalities, 4 two-sided rows, bounds), and whole SQP solves of two Hock-Schittkowski "
         "problems from their standard starts. CPU time per solve, %s; the spread is the coefficient of variation "
         "across repetitions.\n" % reps_text(reps),
         "| problem | time per solve | spread | solver iterations |", "|---|---|---|---|"]
    for n, label in names:
        e = b.get(n)
        if not e:
            continue
        c = cv.get(n)
        # The benchmark's counter "iterations" (solver iterations) overrides its field of that name.
        o.append("| %s | %s | %s | %d |" % (label, us(ns(e)), ("%.1f %%" % (100 * c["cpu_time"])) if c else "–",
                                          int(round(e.get("iterations", 0)))))
    return "\n".join(o) + "\n"


def sec_qppeers(d):
    if os.path.exists(os.path.join(d, "unavailable.txt")):
        return "Not measured: %s.\n" % read(os.path.join(d, "unavailable.txt")).strip()
    versions = read(os.path.join(d, "versions.txt"), "").split()
    o = ["`bench_qp_peers` (benchmarks/qp_peers_bench.cpp): fmp's dense QP, eiquadprog's fixed-size `RtEiquadprog` "
         "(its bounds as 2n rows) and DAQP (bounds native, equalities as active immutable rows; a workspace allocated "
         "once per size, then a full update of the factorisation and data per problem) in one process, on random "
         "dense QPs of the planner's sizes: n variables, n/2 dense equalities, n dense inequalities, bounds on every "
         "variable; 200 of each size, cold starts, setup included. A verdict is wrong when an optimum differs from the "
         "best objective any solver found by more than 1e-6 relative or violates a constraint by more than 1e-6, or "
         "when a feasible problem is declared infeasible; `other`: any other status. Time: per problem the best of 5 "
         "batches of 20 solves; median and 90th percentile over the problems, and the median over the problems of "
         "the solver's time divided by fmp's." +
         (" Peers: eiquadprog `%s`, DAQP `%s`." % (versions[0], versions[1]) if len(versions) == 2 else "") + "\n"]
    for v, label in (("", "The portable build (SSE2)"), ("_scalar", "Scalar (no vectorisation: -fno-tree-vectorize, "
                     "EIGEN_DONT_VECTORIZE; nearer the Cortex-M7)"), ("_avx2", "x86-64-v3 (AVX2 + FMA)")):
        rows = [[x.strip() for x in l.split("|")[1:-1]]
                for l in read(os.path.join(d, "peers%s.txt" % v)).splitlines() if l.startswith("|")]
        col = {name: k for k, name in enumerate(rows[0])}
        verdicts = ["n", "family", "solver", "optimum", "infeasible", "other", "wrong", "median iterations"]
        times = ["n", "solver", "median µs", "p90 µs", "time / fmp's"]
        if not v:
            o += ["Verdicts, the portable build (iterations: each solver's own count):\n",
                  "| " + " | ".join(verdicts) + " |", "|" + "---|" * len(verdicts)]
            o += ["| " + " | ".join(r[col[c]] for c in verdicts) + " |" for r in rows[2:]]
            o.append("")
        o += ["%s, the convex family:\n" % label, "| " + " | ".join(times) + " |", "|" + "---|" * len(times)]
        o += ["| " + " | ".join(r[col[c]] for c in times) + " |" for r in rows[2:] if r[col["family"]] == "convex"]
        digest = re.search(r"digest ([0-9a-f]+)", read(os.path.join(d, "peers%s.txt" % v)))
        if digest:
            o.append("\nDigest of fmp's verdicts and solutions: `%s`." % digest.group(1))
        o.append("")
    return "\n".join(o)


def sec_m7(d):
    if os.path.exists(os.path.join(d, "unavailable.txt")):
        return "Not measured: %s.\n" % read(os.path.join(d, "unavailable.txt")).strip()
    o = ["The planner-only image `fmp_planner_image` (one static FootstepPlanner<float, 4>, the committed models, "
         "default settings, -O3) and the self-test image, under QEMU `mps2-an500` with `-icount`: guest "
         "instructions, not cycles (QEMU models no pipeline, caches or wait states). The commands are the ctests "
         "`cortex_m7.planner_image.icount`, `cortex_m7.selftest.icount` and `cortex_m7.planner_image.size` "
         "(`tests/cross/cortex_m_tests.cmake`), their logs written here.\n"]
    failed = []
    for t in ("cortex_m7.planner_image.icount", "cortex_m7.selftest.icount", "cortex_m7.planner_image.size",
              "cortex_m7.planner_image.deadline", "cortex_m7.node_image", "cortex_m7.node_image.icount",
              "cortex_m7.node_image.size"):
        rc = read(os.path.join(d, t + ".txt.rc"), "?").strip()
        if rc != "0":
            failed.append("%s (exit %s)" % (t, rc))
    size = read(os.path.join(d, "fmp_planner_image.size.txt"), "") or read(
        os.path.join(d, "cortex_m7.planner_image.size.txt"), "")
    fl = re.search(r"flash \(text \+ data load image\): (\d+) B of (\d+) B", size)
    w = re.search(r"weights \(nm.*?\): (\d+) B", size)
    ram = re.search(r"RAM needed: static (\d+) B .*?\+ stack high-water (\d+) B = (\d+) B of (\d+) B", size)
    if fl and ram:
        o.append("- Flash %s B of %s KiB%s. RAM %s B of %s KiB: %s B static plus a stack high-water mark of %s B." %
                 (format(int(fl.group(1)), ","), int(fl.group(2)) // 1024,
                  (" (weights %s B)" % format(int(w.group(1)), ",")) if w else "",
                  format(int(ram.group(3)), ","), int(ram.group(4)) // 1024, format(int(ram.group(1)), ","),
                  format(int(ram.group(2)), ",")))
    log = read(os.path.join(d, "fmp_planner_image.icount.log"), "") or read(
        os.path.join(d, "cortex_m7.planner_image.icount.txt"), "")
    cold = [int(x) for x in re.findall(r"planner\.n4\.float/plan \(cold\), task \d+: (\d+) instructions", log)]
    warm = [int(x) for x in re.findall(r"planner\.n4\.float/replan \(warm\), task \d+: (\d+) instructions", log)]
    M = lambda v: "%.2f M" % (v / 1e6)
    if cold:
        within = sum(v <= 3e6 for v in cold + warm)
        o.append("- Instructions on the image's %d fixed tasks: cold plans %s, warm replans %s; %d of %d within the "
                 "3 M target." % (len(cold), " / ".join(M(v) for v in cold), " / ".join(M(v) for v in warm), within,
                                  len(cold) + len(warm)))
    for m in re.finditer(r"random tasks, (.*?): (\d+) solves, median (\d+), p90 (\d+), max (\d+) instructions; "
                         r"within (\d+): (\d+) of (\d+)", log):
        o.append("- Seeded random tasks, %s: %s solves, median %s, p90 %s, max %s; %s of %s within 3 M." %
                 (m.group(1), m.group(2), M(int(m.group(3))), M(int(m.group(4))), M(int(m.group(5))), m.group(7),
                  m.group(8)))
    dl = read(os.path.join(d, "fmp_planner_image.deadline.log"), "") or read(
        os.path.join(d, "cortex_m7.planner_image.deadline.txt"), "")
    rows = re.findall(r"budget (\d+) instructions: (\d+) cold plans, (\d+) solved, (\d+) cut short \(time_limit\), "
                      r"(\d+) of them with a safe first action\s+mean (\d+), worst overshoot (\d+) \(task \d+\); "
                      r"target 10 % \+ 50000 = (\d+): (\w+)", dl)
    if rows:
        o += ["", "Deadlines on the instruction clock (`cortex_m7.planner_image.deadline`): cold plans of %s seeded "
              "random tasks per budget, the budget in instructions (`fmp::cortex_m::InstructionClock`); the "
              "overshoot is what a plan spends beyond its budget, entry to return.\n" % rows[0][1],
              "| budget | solved | cut short (safe first action) | mean | worst overshoot | target 10 % + 50 k |",
              "|---|---|---|---|---|---|"]
        for b, n, sv, cut, safe, mean, worst, target, verdict in rows:
            o.append("| %s | %s | %s (%s) | %s | %s | %s: %s |" % (M(int(b)), sv, cut, safe, M(int(mean)),
                                                                  format(int(worst), ","), format(int(target), ","),
                                                                  verdict.lower()))
    node = read(os.path.join(d, "fmp_node_image.icount.log"), "") or read(
        os.path.join(d, "cortex_m7.node_image.icount.txt"), "")
    nrun = read(os.path.join(d, "fmp_node_image.log"), "") or read(os.path.join(d, "cortex_m7.node_image.txt"), "")
    nsize = read(os.path.join(d, "fmp_node_image.size.txt"), "") or read(
        os.path.join(d, "cortex_m7.node_image.size.txt"), "")
    rows = re.findall(r"node\.replay/(replay, [^:]+|fallback search[^:]*): (\d+) solves, median (\d+), p90 (\d+), "
                      r"max (\d+) instructions", node)
    if rows:
        o += ["", "The planner node (`fmp_node_image`: one static PlannerNode<float, 4>) on the frames a node received "
              "in a `hil_faults` run (`node_image/recorded_replay.hpp`), in the HIL node's lockstep loop "
              "(`cortex_m7.node_image`, `.icount`, `.size`).\n"]
        note = re.search(r"note node\.replay: (.*)", nrun)
        if note:
            o.append("- Run: %s." % note.group(1).strip())
        nfl = re.search(r"flash \(text \+ data load image\): (\d+) B of (\d+) B", nsize)
        nram = re.search(r"RAM needed: static (\d+) B .*?\+ stack high-water (\d+) B = (\d+) B of (\d+) B", nsize)
        if nfl and nram:
            o.append("- Flash %s B, RAM %s B (%s B static, the replay and its statistics included, plus a stack "
                     "high-water mark of %s B), against %s / %s KiB." %
                     (format(int(nfl.group(1)), ","), format(int(nram.group(3)), ","), format(int(nram.group(1)), ","),
                      format(int(nram.group(2)), ","), int(nfl.group(2)) // 1024, int(nram.group(4)) // 1024))
        o += ["", "| instructions per | count | median | p90 | max |", "|---|---|---|---|---|"]
        for what, n, med, p90, mx in rows:
            o.append("| %s | %s | %s | %s | %s |" % (what, n, format(int(med), ","), format(int(p90), ","),
                                                    format(int(mx), ",")))
        res = re.search(r"fallback reserve: (\d+) us = (\d+) instructions at (\d+) per us", node)
        if res:
            o.append("\nThe fallback search must fit the reserve a %s MHz M7 needs: %s us, %s instructions "
                     "(`cortex_m7.node_image.icount` fails otherwise)." % (res.group(3), res.group(1),
                                                                          format(int(res.group(2)), ",")))
    st = re.search(r"stack: high-water (\d+)", log)
    self = read(os.path.join(d, "fmp_selftest.icount.log"), "") or read(
        os.path.join(d, "cortex_m7.selftest.icount.txt"), "")
    meas = re.findall(r"measure (mlp|qp|planner)\.([\w.]+)/([^:]+): (\d+) instructions", self)
    if meas:
        o += ["", "The self-test image's measurements (instructions per call):\n", "| what | instructions |",
              "|---|---|"]
        for kind, what, op, n in meas:
            o.append("| %s %s, %s | %s |" % (kind, what, op.strip(), format(int(n), ",")))
    rq = re.findall(r"measure qp\.random\.(float|double)/n = (\d+), .*?: (\d+) of (\d+) solved, median (\d+), "
                    r"p90 (\d+), max (\d+) instructions; active-set changes median (\d+), max (\d+)", self)
    if rq:
        o += ["", "The QP on random dense problems of the planner's sizes, the recipe of `bench_qp_peers` (n variables, "
              "n/2 equalities, n inequalities, bounds, cold setup + solve, 50 problems per size, each checked solved "
              "at a feasible point); the host comparison with eiquadprog and DAQP is in \"The QP beside eiquadprog "
              "and DAQP\" above:\n", "| scalar, n | solved | median | p90 | max | active-set changes, median / max |",
              "|---|---|---|---|---|---|"]
        for sc, n, ok, tot, med, p90, mx, itm, itx in rq:
            o.append("| %s, %s | %s of %s | %s | %s | %s | %s / %s |" % (sc, n, ok, tot, format(int(med), ","),
                                                                     format(int(p90), ","), format(int(mx), ","),
                                                                     itm, itx))
    o.append("\nThe networks' multiply-adds run in ARMv7E-M kernels (`fmp/mlp/arm_kernels.hpp`). On hardware, "
             "`time_budget_us` bounds a solve's tail.")
    if failed:
        o.append("\n**Not all measurements ran**: %s; the figures above are those that did." % ", ".join(failed))
    return "\n".join(o) + "\n"


def sec_hil(d):
    o = ["The planner node and the aSLIP plant as two processes over vcan0 (in a user-mode-linux guest when the "
         "kernel has no CAN), in lockstep on the plant's bus clock, so every outcome is a function of the seed and "
         "not of the machine's load. The commands are the ctests (`tests/hil/CMakeLists.txt` holds their scenario "
         "arguments and checks), their outputs written here.\n"]
    names = {"hil_closed_loop_margin": "margin_10k", "hil_closed_loop_nomargin": "nomargin_3k", "hil_faults": "faults_3k"}
    skipped = False
    for t, n in names.items():
        rc = read(os.path.join(d, t + ".txt.rc"), "?").strip()
        if rc == "77":
            skipped = True
            continue
        js = os.path.join(d, "out", n + ".json")
        if not os.path.exists(js):
            o.append("- `%s`: no summary (exit %s)." % (t, rc))
            continue
        s = json.loads(read(js))
        verdict = "its checks passed" if rc == "0" else "**its checks FAILED (exit %s)**" % rc
        fb = s["fallbacks_by_source"]
        if t == "hil_closed_loop_margin":
            o.append("- Margin planner, %s steps, random goals every 20: %s of %s apexes answered, %d falls, %d "
                     "fallbacks, %d deadline misses; %s." %
                     (format(s["steps"], ","), format(s["answered"], ","), format(s["steps"], ","), s["falls"],
                      s["fallbacks"], s["deadline_misses"], verdict))
        elif t == "hil_closed_loop_nomargin":
            by = ", ".join("%s %d" % (k, v) for k, v in s["falls_by_status"].items() if v)
            o.append("- No-margin planner, same scenario, %s steps: %d falls (%s); %s." %
                     (format(s["steps"], ","), s["falls"], by or "none", verdict))
        else:
            f = s["faults"]
            o.append("- Faults on the ApexState and GoalCommand frames (%g %% dropped, %g %% corrupted, %g %% "
                     "duplicated, %g %% delayed; injected: %d / %d / %d / %d), %d junk frames per step, sensor noise "
                     "and pushes, %s steps: %s answered, %d falls, %d flagged fallbacks (%s); %s (every injected "
                     "fault accounted for, by the node and in the candump log)." %
                     (f["drop_pct"], f["corrupt_pct"], f["duplicate_pct"], f["delay_pct"], f["dropped"],
                      f["corrupted"], f["duplicated"], f["delayed"], s["junk"]["per_step"], format(s["steps"], ","),
                      format(s["answered"], ","), s["falls"], s["fallbacks"],
                      ", ".join("%s %d" % (k, v) for k, v in fb.items() if v) or "none", verdict))
    if skipped:
        o.append("- Not measured: no kernel with CAN available (vcan or user-mode-linux).")
    bench_out = read(os.path.join(d, "hil-bench.txt"), "")
    lines = [l.replace("hil-bench: ", "", 1) for l in bench_out.splitlines() if l.startswith("hil-bench:")]
    if lines:
        o += ["", "Wall clock (`scripts/hil-bench.sh`: real time, l0 = 1 m, faults and `cangen` junk on the bus; "
              "reported, not asserted, and dependent on the machine's load):\n"]
        o += ["- " + l for l in lines]
    return "\n".join(o) + "\n"


def sec_robots(d):
    root = os.path.join(d, "small-hopper")
    rep = json.loads(read(os.path.join(root, "models", "report.json")))
    summ = json.loads(read(os.path.join(root, "eval", "summary.json")))
    hdr = header_provenance(os.path.join(root, "include", "fmp", "models", "failure_margin.hpp"))
    rm, mm = rep["return_map"], rep["margin"]
    o = ["`robots/small-hopper.json`: a 2 kg hopper with a 0.5 m leg, K = 1177.2 N/m (k = K L0 / (m g) = 30), "
         "damping ratio 0.2, friction 0.7, its own box. `scripts/robot-chain.sh` trains its models (configuration "
         "`%s`, seed %s, %s samples), exports them to a directory of their own, builds the planner tools against "
         "them (CMake `FMP_ROBOT`, `FMP_MODELS_DIR`), runs Table I on %d tasks against its simulator and a lockstep "
         "HIL run. The headers name %s.\n" % (rep["configuration"], rep["seed"], "{:,}".format(rep["samples"]),
                                              summ["tasks"], hdr.get("robot", "?")),
         "- Models: P weighted RMS %.4f on fresh valid samples; M precision %.1f %% and inclusion %.1f %% at its "
         "chosen threshold eps = %s on fresh uniform samples; planner epsilon %s (the paper robot's: `Learned "
         "models` above)." % (rm["fresh_test"]["weighted_rms_total"], 100 * mm["chosen"]["precision"],
                              100 * mm["chosen"]["inclusion"], sig(mm["chosen"]["epsilon"]), sig(summ["epsilon"])),
         "",
         "Table I of the second robot (declared infeasible / invalid / valid %, then the closed loop's reached "
         "share and valid / truly feasible):",
         "",
         "| horizon, objective | margin | no margin | margin: closed loop reached, valid / feasible |",
         "|---|---|---|---|"]
    cells = {c["cell"]: c for c in summ["cells"] if c["solver"] == "sqp"}
    for h in (3, 4):
        for obj, name in (("state", "state objective"), ("none", "no objective")):
            m, p = cells["N%d/%s/margin" % (h, obj)], cells["N%d/%s/no-margin" % (h, obj)]
            cl = m.get("closed_loop", {})
            gt = m.get("ground_truth", {})
            o.append("| %d steps, %s | %s / %s / %s | %s / %s / %s | %s %%, %s %% |" % (
                h, name, m["infeasible_pct"], m["invalid_pct"], m["valid_pct"], p["infeasible_pct"],
                p["invalid_pct"], p["valid_pct"], "%.1f" % cl["reached_pct"] if cl else "–",
                "%.1f" % gt["valid_over_feasible_pct"] if gt else "–"))
    plant = {}
    for line in read(os.path.join(d, "chain.txt"), "").splitlines():
        if line.startswith("plant-json: "):
            plant = json.loads(line[len("plant-json: "):])
    if plant:
        fb = plant["fallbacks_by_source"]
        o.append("\n- HIL: %s lockstep steps, margin planner N = 4 against `hil_plant --robot`: %s answered, %s "
                 "deadline misses, %s falls; %s plans and %s fallbacks (previous plan %s, max margin %s); goal "
                 "tracking over the last 3 steps of each goal: reached (< 0.05) %.1f %%." % (
                     "{:,}".format(plant["steps"]), plant["answered"], plant["deadline_misses"], plant["falls"],
                     plant["plans"], plant["fallbacks"], fb["previous_plan"], fb["max_margin"],
                     100 * plant["goal_tracking"]["reached_share"]))
    else:
        o.append("\n- HIL: not run here (no CAN-capable kernel or guest).")
    return "\n".join(o) + "\n"


def sec_suite(d):
    log = read(os.path.join(d, "test.log"), "").splitlines()
    rc = read(os.path.join(d, "rc.txt"), "?").strip()
    if not log:
        return "Not measured: no output.\n"
    t0 = int(log[0].split(" ", 1)[0])
    t_end = int(log[-1].split(" ", 1)[0])
    stages, cur = [], None
    for line in log:
        ts, _, text = line.partition(" ")
        ts = int(ts)
        if text.startswith("== ") and not text.startswith("== all"):
            cur = {"name": text[3:], "start": ts, "tests": "", "test_s": ""}
            stages.append(cur)
        elif cur is not None:
            m = re.search(r"tests passed, (\d+) tests failed out of (\d+)", text)
            if m:
                cur["tests"] = "%d tests, %s failed" % (int(m.group(2)), m.group(1))
            m = re.search(r"Total Test time \(real\) =\s*([0-9.]+) sec", text)
            if m:
                cur["test_s"] = "%.0f s" % float(m.group(1))
    for i, s in enumerate(stages):
        s["end"] = stages[i + 1]["start"] if i + 1 < len(stages) else t_end
    o = ["`bash scripts/test.sh` (the README's second command): %.1f minutes on this machine, exit status %s. The "
         "first stage includes the dependency check (`scripts/install-deps.sh`).\n" % ((t_end - t0) / 60.0, rc),
         "| stage | wall time (build + tests) | tests | test time |", "|---|---|---|---|"]
    for s in stages:
        o.append("| %s | %.1f min | %s | %s |" % (s["name"], (s["end"] - s["start"]) / 60.0, s["tests"] or "–",
                                                 s["test_s"] or "–"))
    o.append("\nWhere the time goes: `docs/design-notes.md`, \"What the test suite's build costs\".")
    return "\n".join(o) + "\n"


def section(name, d):
    body = ""
    if os.path.exists(os.path.join(d, "skipped.txt")):
        body = "Skipped in --quick.\n"
    elif os.path.exists(os.path.join(d, "failed.txt")):
        body = "**Not measured: %s.**\n" % read(os.path.join(d, "failed.txt")).strip()
    else:
        body = globals()["sec_" + name](d)
    out = [MARK % name, "## " + TITLES[name], stamp(d, name not in ("m7", "suite")), "", body.rstrip("\n")]
    c = commands(d)
    if c and not os.path.exists(os.path.join(d, "skipped.txt")):
        out += ["", c.rstrip("\n")]
    return "\n".join(out) + "\n"


def split_sections(text):
    parts, cur = {}, None
    for line in text.splitlines(keepends=True):
        m = re.match(r"<!-- measure\.sh section: (\w+) -->", line)
        if m:
            cur = m.group(1)
            parts[cur] = ""
        if cur:
            parts[cur] += line
    return parts


def assemble(out, work, selected, order):
    selected, order = selected.split(), order.split()
    old = split_sections(read(out, "")) if os.path.exists(out) else {}
    quick = E.get("M_QUICK") == "1"
    h = ["# Measured results", "",
         "Generated by `scripts/measure.sh`: do not edit by hand. `bash scripts/measure.sh` regenerates the whole "
         "file, `--only SECTION[,SECTION]` one part of it (the others are kept as they are), `--quick` a fast, "
         "rough version. Every section names the commit, the date, the machine and the commands that produced "
         "its figures; a commit ending in `-dirty` had uncommitted changes.", "",
         "Last run: commit `%s`, %s%s; sections regenerated: %s." %
         (E["M_COMMIT"], E["M_DATE"], ", **--quick**" if quick else "", ", ".join(selected)),
         "Machine: %s, %s CPUs (`nproc`), %s, %s; compiler %s; host build %s." %
         (E["M_ARCH"], E["M_NPROC"], E["M_CPU"], E["M_KERNEL"], E["M_COMPILER"], E["M_FLAVOUR"]),
         "", "The machine may have been shared with other builds and tests while measuring (load average %s at the "
         "start, %s at the end), so treat the times as upper bounds. Instruction counts on the Cortex-M7 come from "
         "QEMU `-icount`, not cycles. Outcome shares, iteration and instruction counts do not depend on the load." %
         (E["M_LOAD_START"].replace(" ", " / "), E.get("M_LOAD_END", "?").replace(" ", " / ")), ""]
    body = []
    for s in order:
        if s in selected:
            body.append(read(os.path.join(work, s + ".md")))
        elif s in old:
            body.append(old[s].rstrip("\n") + "\n")
        else:
            body.append("%s\n## %s\nNot measured yet: `bash scripts/measure.sh --only %s`%s.\n" %
                        (MARK % s, TITLES[s], s, " (the whole test suite, timed; tens of minutes)" if s == "suite" else ""))
    sys.stdout.write("\n".join(h) + "\n" + "\n".join(body))


# Per section, what a measured body must contain (a figure in the format written above).
EXPECT = {
    "sim": [r"^\| default \(1e-10, 1e-11\) \| [0-9.]+ µs \| [0-9.]+ \|$", r"^\| valid \| [0-9.]+ \|$"],
    "models": [r"weighted RMS [0-9.]+ ", r"precision [0-9.]+ % and inclusion [0-9.]+ %"],
    "table1": [r"^\| 4 steps, state objective \| [0-9.]+ / [0-9.]+ / \**[0-9.]+\**, [0-9.]+ (µs|ms) \|"],
    "ipopt": [r"^\| N4, none, margin \| [0-9.]+ / [0-9.]+ / [0-9.]+ \| [0-9.]+ / [0-9.]+ / [0-9.]+ \|"],
    "hs": [r"^\| double \| \d+ / \d+ \| \d+ / \d+ \|$", r"^\| float \| \d+ / \d+ \| \d+ / \d+ \|$"],
    "planner": [r"^\| state objective \(the default\) \| [0-9.]+ \| [0-9.]+ (µs|ms) / \**[0-9.]+ (µs|ms)\**"],
    "qp": [r"^\| QP of the N = 4 planner's size, cold, double \| [0-9.]+ (µs|ms) \|"],
    "qppeers": [r"^\| 26 \| DAQP \| [0-9.]+ \| [0-9.]+ \| [0-9.]+ \|$"],
    "m7": [r"^- Flash [0-9,]+ B of \d+ KiB", r"cold plans [0-9.]+ M"],
    "hil": [r"^- Margin planner, [0-9,]+ steps", r"^- Faults on the ApexState"],
    "robots": [r"^\| 4 steps, no objective \| [0-9.]+ / [0-9.]+ / [0-9.]+ \|", r"^- HIL: [0-9,]+ lockstep steps"],
    "suite": [r"^\| .* \| [0-9.]+ min \|"],
}
OK_WITHOUT_FIGURES = (r"^Skipped in --quick\.$", r"^Not measured( yet)?: ", r"^\*\*Not measured: ")


def check(path, mode):
    text = read(path, "")
    errs = []
    if mode == "strict" and re.search(r"^Last run: .*--quick", text, re.M):
        errs.append("the output of --quick, not of a full run")
    if not text.startswith("# Measured results\n"):
        errs.append("does not start with '# Measured results'")
    for pat in (r"^Generated by `scripts/measure\.sh`", r"^Last run: commit `[0-9a-f]{7,}(-dirty)?`, \d{4}-\d\d-\d\d "
                r"\d\d:\d\d UTC", r"^Machine: .*CPUs \(`nproc`\).*compiler ", r"may have been shared"):
        if not re.search(pat, text, re.M):
            errs.append("header: no line matching /%s/" % pat)
    parts = split_sections(text)
    for s in TITLES:
        p = parts.get(s)
        if p is None:
            errs.append("no section '%s'" % s)
            continue
        if "\n## %s\n" % TITLES[s] not in p:
            errs.append("section '%s': no heading '## %s'" % (s, TITLES[s]))
        # A full run may lack a tool (Ipopt, the cross toolchain, a CAN kernel), not a measurement.
        if mode == "strict" and re.search(OK_WITHOUT_FIGURES[2], p, re.M):
            errs.append("section '%s': its measurement failed" % s)
            continue
        allowed = OK_WITHOUT_FIGURES if mode == "quick" else OK_WITHOUT_FIGURES[1:2]
        if any(re.search(q, p, re.M) for q in allowed):
            continue
        if re.search(OK_WITHOUT_FIGURES[0], p, re.M):
            errs.append("section '%s': skipped by --quick" % s)
            continue
        if not re.search(r"^_Measured: commit `[0-9a-f]{7,}(-dirty)?`, \d{4}-\d\d-\d\d \d\d:\d\d UTC, ", p, re.M):
            errs.append("section '%s': no stamp line" % s)
        if "\nCommands (" not in p:
            errs.append("section '%s': no commands" % s)
        for q in EXPECT[s]:
            if not re.search(q, p, re.M):
                errs.append("section '%s': no line matching /%s/" % (s, q))
    for e in errs:
        print("%s: %s" % (path, e))
    if not errs:
        print("%s: the layout of scripts/measure.sh, %d sections" % (path, len(parts)))
    return 1 if errs else 0


if __name__ == "__main__":
    cmd = sys.argv[1]
    if cmd == "section":
        sys.stdout.write(section(sys.argv[2], sys.argv[3]))
    elif cmd == "assemble":
        assemble(*sys.argv[2:6])
    elif cmd == "models-match":
        sys.exit(0 if models_match(sys.argv[2], *sys.argv[3:]) else 1)
    elif cmd == "check":
        sys.exit(check(sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else "strict"))
    else:
        sys.exit("unknown command " + cmd)
PYEOF
}

main "$@"
