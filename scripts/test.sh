#!/usr/bin/env bash
# The whole test suite: installs dependencies, then builds and runs
#   1. the host build (Release): unit, integration and HIL tests (ctest),
#   2. the same tests under AddressSanitizer + UndefinedBehaviorSanitizer (clang; HIL excluded),
#   3. the cross builds (aarch64 under qemu-aarch64, Cortex-M7 under qemu-system-arm),
#      when their presets exist.
# It prints each stage's wall time at the end. Exit status is non-zero if any stage fails.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
times=()
# timed LABEL COMMAND...: runs COMMAND and records its wall time for the summary at the end.
timed() {
  local label=$1 t0=$SECONDS
  shift
  "$@"
  times+=("$(printf '%-28s %5d s' "$label" $((SECONDS - t0)))")
}

timed "dependencies" bash scripts/install-deps.sh

echo "== host build (Release)"
cmake --preset host >/dev/null
timed "host build" cmake --build --preset host -j"$jobs"
timed "host tests" ctest --preset host -j"$jobs"

echo "== sanitizer build (ASan + UBSan)"
cmake --preset asan >/dev/null
timed "sanitizer build" cmake --build --preset asan -j"$jobs"
timed "sanitizer tests" ctest --preset asan -j"$jobs"

for preset in aarch64 cortex-m7; do
  if cmake --list-presets 2>/dev/null | grep -q "\"$preset\""; then
    echo "== cross build: $preset"
    cmake --preset "$preset" >/dev/null
    timed "$preset build" cmake --build --preset "$preset" -j"$jobs"
    timed "$preset tests" ctest --preset "$preset" -j"$jobs"
  fi
done
echo "== stage times ($jobs jobs)"
printf '  %s\n' "${times[@]}"
printf '  %-28s %5d s\n' "total" "$SECONDS"
echo "== all test stages passed"
