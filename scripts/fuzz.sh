#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz, a clang project of its own) into build/fuzz and
# runs each target on a fresh copy of its seed corpus (tests/fuzz/corpus/<target>):
# - SECONDS: for that long, with a fresh random seed (exploration; what it finds depends on the
#   machine's speed and load);
# - --smoke: a fixed number of inputs per target with a fixed seed, so every run executes the
#   same inputs whatever the load (the suite's fuzz_smoke). A crash this finds is
#   reproducible: add its input to the corpus as regression_<what>.
# Prints one line per target (executions, crashes); crash inputs go to
# build/fuzz/artifacts/<target>/, full logs to build/fuzz/logs/<target>.log.
# Exit status: 0 when every target built and ran without a crash, 1 on a crash, 2 when the
# build (or the toolchain: clang++, libFuzzer) is missing.
#
# Usage: scripts/fuzz.sh SECONDS|--smoke [TARGET...]     (TARGET: fuzz_csv or csv; default: all)
# Environment: FMP_FUZZ_JOBS (build jobs and targets run at once, default 2), FMP_FUZZ_RSS_MB (default 2048).
set -uo pipefail
cd "$(dirname "$0")/.."

all_targets=(fuzz_can_decode fuzz_node fuzz_csv fuzz_qp_file fuzz_model_file fuzz_npy fuzz_robot)
if [ $# -lt 1 ] || { [ "$1" != --smoke ] && { ! [[ "$1" =~ ^[0-9]+$ ]] || [ "$1" -lt 1 ]; }; }; then
  echo "usage: $0 SECONDS|--smoke [TARGET...]   targets: ${all_targets[*]}" >&2
  exit 2
fi
smoke=0
seconds=$1
[ "$1" = --smoke ] && smoke=1
shift
targets=()
for t in "$@"; do
  t=fuzz_${t#fuzz_}
  if [[ " ${all_targets[*]} " != *" $t "* ]]; then
    echo "fuzz: unknown target '$t' (known: ${all_targets[*]})" >&2
    exit 2
  fi
  targets+=("$t")
done
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")

build=build/fuzz
jobs=${FMP_FUZZ_JOBS:-2}
rss_mb=${FMP_FUZZ_RSS_MB:-2048}
start=$SECONDS

if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ not found (apt-get install clang-14)" >&2
  exit 2
fi
generator=()
command -v ninja >/dev/null && [ ! -f "$build/CMakeCache.txt" ] && generator=(-G Ninja)
mkdir -p "$build"
if ! cmake -S tests/fuzz/project -B "$build" "${generator[@]}" -DCMAKE_CXX_COMPILER=clang++ \
     >"$build/configure.log.tmp" 2>&1; then
  cat "$build/configure.log.tmp" >&2
  echo "fuzz: configuring $build failed" >&2
  exit 2
fi
mv "$build/configure.log.tmp" "$build/configure.log"
# Only the targets asked for: a run of one target does not wait for the others to compile.
if ! cmake --build "$build" -j"$jobs" --target "${targets[@]}"; then
  echo "fuzz: build failed (libFuzzer runtime missing? apt-get install libfuzzer-14-dev)" >&2
  exit 2
fi
echo "fuzz: build ready after $((SECONDS - start)) s"

# Per-target limits: the node replays at most 32 events (6 + 32 * 12 bytes), so longer inputs
# only waste mutations; 40 frames per CAN input keep it at several thousand runs a second
# (a 150 s run with 4 KiB inputs managed 2500/s).
max_len_of() {
  case $1 in
    fuzz_node) echo 390 ;;
    fuzz_can_decode) echo 524 ;;
    *) echo 4096 ;;
  esac
}

# Inputs per target in a --smoke run: a few seconds each on a 2-core machine (the node plans, so
# it runs about 150 inputs a second; the readers thousands).
smoke_runs_of() {
  case $1 in
    fuzz_node) echo 1000 ;;
    fuzz_npy) echo 10000 ;;
    fuzz_qp_file) echo 50000 ;;
    *) echo 20000 ;;
  esac
}
readonly smoke_seed=1
# A fixed seed alone does not fix the inputs: libFuzzer also mutates with values the target
# compared (pointers among them), which move with address-space randomisation, and it rereads
# the corpus on a timer. The smoke run turns both off.
no_aslr=()
if setarch -R true 2>/dev/null; then
  no_aslr=(setarch -R)
elif [ $smoke -eq 1 ]; then
  echo "fuzz: warning: setarch -R is not permitted here; the smoke inputs may vary between runs" >&2
fi

mkdir -p "$build/logs"
# run_target T: one in-process run of T (no -jobs/-fork: a single worker, its statistics in its
# own output); -timeout is per input, -rss_limit_mb also caps single allocations
# (malloc_limit_mb). Writes its exit status to logs/T.rc.
run_target() {
  local t=$1 corpus=$build/corpus/${1#fuzz_} artifacts=$build/artifacts/$1 log=$build/logs/$1.log
  rm -rf "$corpus"
  mkdir -p "$corpus" "$artifacts"
  cp tests/fuzz/corpus/"${t#fuzz_}"/* "$corpus"/ 2>/dev/null || true
  find "$artifacts" -type f | wc -l >"$build/logs/$t.before"
  local limit=(-max_total_time="$seconds")
  local launch=()
  if [ $smoke -eq 1 ]; then
    limit=(-runs="$(smoke_runs_of "$t")" -seed=$smoke_seed -reload=0)
    launch=("${no_aslr[@]}")
  fi
  "${launch[@]}" "$build/$t" "$corpus" "${limit[@]}" -print_final_stats=1 -rss_limit_mb="$rss_mb" \
    -timeout=10 -max_len="$(max_len_of "$t")" -artifact_prefix="$artifacts/" >"$log" 2>&1
  echo $? >"$build/logs/$t.rc"
}
# The targets run $jobs at a time (each is one process); the report follows the target order.
running=0
for t in "${targets[@]}"; do
  run_target "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n
    running=$((running - 1))
  fi
done
wait
status=0
total_execs=0
for t in "${targets[@]}"; do
  artifacts=$build/artifacts/$t
  log=$build/logs/$t.log
  rc=$(cat "$build/logs/$t.rc" 2>/dev/null || echo 1)
  before=$(cat "$build/logs/$t.before" 2>/dev/null || echo 0)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  [ -z "$execs" ] && execs=$(grep -o '^#[0-9]*' "$log" | tail -1 | tr -d '#')
  execs=${execs:-0}
  crashes=$(($(find "$artifacts" -type f | wc -l) - before))
  [ "$rc" -ne 0 ] && [ $crashes -eq 0 ] && crashes=1  # died without saving an input
  total_execs=$((total_execs + execs))
  if [ $smoke -eq 1 ]; then
    printf '%-16s %12s executions  %d crashes  (seed %d, exit %d)\n' "$t" "$execs" "$crashes" $smoke_seed "$rc"
  else
    printf '%-16s %12s executions  %d crashes  (%s s, exit %d)\n' "$t" "$execs" "$crashes" "$seconds" "$rc"
  fi
  if [ $crashes -gt 0 ]; then
    status=1
    grep -E -A40 'ERROR: |fuzz invariant violated|terminate called|runtime error' "$log" | head -60 >&2
    find "$artifacts" -type f -newer "$build/configure.log" | sed 's/^/  input: /' >&2
  fi
done
echo "fuzz: $total_execs executions in total, $((SECONDS - start)) s wall time"
exit $status
