#!/usr/bin/env bash
# The whole test suite: installs dependencies, then builds and runs
#   1. the host build (Release): unit, integration and HIL tests (ctest),
#   2. the same tests under AddressSanitizer + UndefinedBehaviorSanitizer (HIL excluded),
#   3. the cross builds (aarch64 under qemu-aarch64, Cortex-M7 under qemu-system-arm),
#      when their presets exist.
# Exit status is non-zero if any stage fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)

echo "== host build (Release)"
cmake --preset host >/dev/null
cmake --build --preset host -j"$jobs"
ctest --preset host -j"$jobs"

echo "== sanitizer build (ASan + UBSan)"
cmake --preset asan >/dev/null
cmake --build --preset asan -j"$jobs"
ctest --preset asan -j"$jobs"

for preset in aarch64 cortex-m7; do
  if cmake --list-presets 2>/dev/null | grep -q "\"$preset\""; then
    echo "== cross build: $preset"
    cmake --preset "$preset" >/dev/null
    cmake --build --preset "$preset" -j"$jobs"
    ctest --preset "$preset" -j"$jobs"
  fi
done
echo "== all test stages passed"
