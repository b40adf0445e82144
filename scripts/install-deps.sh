#!/usr/bin/env bash
# Installs every Debian 12 package the project needs. Idempotent: packages already
# present are skipped, so a second run costs only a dpkg query.
# Usage: scripts/install-deps.sh [--cross] [--hil]   (default: everything)
set -euo pipefail

core=(build-essential cmake ninja-build pkg-config libeigen3-dev catch2 libnanoflann-dev
      nlohmann-json3-dev libbenchmark-dev gnuplot-nox python3-numpy coinor-libipopt-dev
      python3-dev pybind11-dev doxygen clang-14 libclang-rt-14-dev libfuzzer-14-dev)
cross=(g++-aarch64-linux-gnu qemu-user gcc-arm-none-eabi libnewlib-arm-none-eabi
       libstdc++-arm-none-eabi-newlib qemu-system-arm)
hil=(user-mode-linux can-utils busybox-static)

want=("${core[@]}" "${cross[@]}" "${hil[@]}")

missing=()
for p in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#want[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
apt_opts=(-o DPkg::Lock::Timeout=600 -y -q --no-install-recommends)
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get "${apt_opts[@]}" update
$SUDO apt-get "${apt_opts[@]}" install "${missing[@]}"
