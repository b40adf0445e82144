#!/usr/bin/env bash
# run-in-guest.sh — run a command on a Linux kernel that has CAN, with vcan0 up.
#
#   host_tools/hil/run-in-guest.sh [options] [--] COMMAND [ARGS...]
#
# If the host can have vcan0 (it exists, or `ip link add dev vcan0 type vcan` works), COMMAND
# runs directly on the host, one run at a time (a lock file in FMP_HIL_WORKDIR). Otherwise a user-mode-linux guest (Debian's user-mode-linux
# package) boots as an ordinary process: its root is the host's / through hostfs, read-only,
# so every host binary and library (and the build tree) is visible at the same path; it loads
# can, can-raw, can-dev and vcan, brings up vcan0 (txqueuelen 10000), runs COMMAND in the same
# working directory, and powers off. COMMAND's stdout+stderr come back on this script's stdout
# and its exit status becomes this script's exit status.
#
# Options:
#   --timeout SEC   bound on the whole run, boot included (default 300); on expiry exit 124
#   --rw DIR        make DIR (created if missing) writable in the guest; repeatable. Everything
#                   else is read-only there, except tmpfs /tmp, /run and /dev/shm
#   --env NAME      pass environment variable NAME into the guest; repeatable (PATH, HOME,
#                   LANG, LC_ALL and every FMP_* variable are always passed)
#   --mem MB        guest memory (default 512)
#   --guest         always boot the guest, even if the host has vcan
#   --host          never boot the guest: fail (exit 77) if the host cannot have vcan0
#   --keep          keep the work directory (console log, init script) and print its path
# Environment: FMP_UML (kernel binary), FMP_UML_MODULES (module dir), FMP_HIL_WORKDIR (parent
# of the work directory, default /var/tmp), FMP_HIL_MODE=guest|host (same as --guest/--host).
# Exit status: COMMAND's; 124 timeout; 125 the guest died without reporting; 77 no way to get
# a CAN-capable kernel (ctest: SKIP_RETURN_CODE 77); 2 usage or setup error.
set -uo pipefail

me=run-in-guest
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
timeout_s=300
mem_mb=512
mode=${FMP_HIL_MODE:-auto}
keep=0
rw_dirs=()
env_names=(PATH HOME LANG LC_ALL)

die() { echo "$me: $*" >&2; exit 2; }
usage() { sed -n '2,/^set -uo/p' "$0" | sed -e '$d' -e 's/^# \{0,1\}//' >&2; exit 2; }

while [ $# -gt 0 ]; do
  case $1 in
    --timeout) timeout_s=${2:?}; shift 2 ;;
    --rw) rw_dirs+=("$(mkdir -p "${2:?}" && cd "$2" && pwd)") || die "cannot create $2"; shift 2 ;;
    --env) env_names+=("${2:?}"); shift 2 ;;
    --mem) mem_mb=${2:?}; shift 2 ;;
    --guest) mode=guest; shift ;;
    --host) mode=host; shift ;;
    --keep) keep=1; shift ;;
    -h|--help) usage ;;
    --) shift; break ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || usage
for n in $(compgen -e | grep '^FMP_' || true); do env_names+=("$n"); done

# ---- 1. on the host, if it can have vcan0 ----------------------------------------------------
host_vcan() {
  command -v ip > /dev/null || return 1
  if ip link show vcan0 > /dev/null 2>&1; then
    ip link set up vcan0 2> /dev/null || true
    ip link show vcan0 | grep -q 'UP' || return 1
    return 0
  fi
  { ip link add dev vcan0 type vcan 2> /dev/null ||
    { modprobe vcan 2> /dev/null && ip link add dev vcan0 type vcan 2> /dev/null; }; } || return 1
  ip link set vcan0 txqueuelen 10000 2> /dev/null || true
  ip link set up vcan0 2> /dev/null || return 1
}
if [ "$mode" != guest ] && host_vcan; then
  echo "$me: host kernel has vcan0; running on the host" >&2
  # Runs on the host share its one vcan0, so they take turns; guests each have their own.
  exec 9> "${FMP_HIL_WORKDIR:-/var/tmp}/fmp-hil-host-vcan0.lock" || die "cannot open the host vcan0 lock file"
  flock -w "$timeout_s" 9 || { echo "$me: vcan0 still in use by another host run after $timeout_s s" >&2; exit 124; }
  timeout --kill-after=5 "$timeout_s" "$@"
  rc=$?
  [ $rc -eq 124 ] && echo "$me: command timed out after $timeout_s s" >&2
  exit $rc
fi
if [ "$mode" = host ]; then
  echo "$me: the host kernel cannot create vcan0 (no CAN support?) and --host was given" >&2
  exit 77
fi

# ---- 2. in a user-mode-linux guest -------------------------------------------------------------
uml=${FMP_UML:-}
if [ -z "$uml" ]; then
  for c in linux.uml /usr/bin/linux.uml linux; do
    if command -v "$c" > /dev/null 2>&1; then uml=$(command -v "$c"); break; fi
  done
fi
if [ -z "$uml" ] || ! [ -x "$uml" ]; then
  cat >&2 << MSG
$me: the host kernel has no vcan, and user-mode-linux is not installed, so there is no
$me: kernel with CAN to run in. Install it (Debian: apt-get install user-mode-linux can-utils
$me: busybox-static, which scripts/install-deps.sh --hil does), or set FMP_UML to a UML kernel.
MSG
  exit 77
fi
moddir=${FMP_UML_MODULES:-}
if [ -z "$moddir" ]; then
  for d in /usr/lib/uml/modules/*/; do [ -f "$d/kernel/net/can/can.ko" ] && moddir=${d%/}; done
fi
[ -n "$moddir" ] && [ -f "$moddir/kernel/net/can/can.ko" ] ||
  { echo "$me: no UML CAN modules found (looked in /usr/lib/uml/modules/*/kernel/net/can; set FMP_UML_MODULES)" >&2; exit 77; }
busybox=$(command -v busybox || true)
[ -n "$busybox" ] || { echo "$me: busybox (busybox-static) is needed in the guest for insmod/poweroff" >&2; exit 77; }
ipbin=$(command -v ip || true)
[ -n "$ipbin" ] || { echo "$me: iproute2 'ip' is needed in the guest to create vcan0" >&2; exit 77; }

work=$(mktemp -d "${FMP_HIL_WORKDIR:-/var/tmp}/fmp-hil.XXXXXX") || die "cannot create a work directory"
mkdir -p "$work/out" "$work/uml"
cleanup() { [ $keep -eq 1 ] || rm -rf "$work"; }

# Debian 12's UML 6.1 restores FP state with a fixed-size XSAVE buffer that newer host kernels
# reject on CPUs with AVX-512/AMX; the shim makes the sizes agree (see uml_xstate_shim.c).
preload=""
if command -v cc > /dev/null 2>&1 &&
   cc -O2 -shared -fPIC -o "$work/uml_xstate_shim.so" "$here/uml_xstate_shim.c" -ldl 2> "$work/shim.err"; then
  preload="$work/uml_xstate_shim.so"
else
  echo "$me: warning: could not build the UML xstate shim (no cc?); the guest may crash on AVX-512 hosts" >&2
fi

under_tmp=0
for a in "$PWD" "$work" "${rw_dirs[@]}" "$@"; do case $a in /tmp|/tmp/*) under_tmp=1 ;; esac; done
q() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/'\\\\''/g")"; }
cmdline=""
for a in "$@"; do cmdline="$cmdline $(q "$a")"; done
out="$work/out"
{
  echo '#!/bin/sh'
  echo "# generated by $me: PID 1 of the UML guest"
  echo 'PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin; export PATH'
  echo "BB=$(q "$busybox"); OUT=$(q "$out"); MOD=$(q "$moddir/kernel")"
  echo 'mount -t proc proc /proc; mount -t sysfs sysfs /sys'
  echo 'mount -t devtmpfs devtmpfs /dev 2>/dev/null'
  echo 'mkdir -p /dev/pts /dev/shm 2>/dev/null; mount -t devpts devpts /dev/pts 2>/dev/null; mount -t tmpfs tmpfs /dev/shm'
  # A fresh tmpfs on /tmp, unless the command needs the host's /tmp (then TMPDIR=/dev/shm).
  if [ $under_tmp -eq 0 ]; then echo 'mount -t tmpfs tmpfs /tmp'; else echo 'TMPDIR=/dev/shm; export TMPDIR'; fi
  echo 'mount -t tmpfs tmpfs /run'
  echo 'mount -t hostfs -o "$OUT" hostfs "$OUT" || { echo "guest: cannot mount $OUT"; $BB poweroff -f; }'
  for d in "${rw_dirs[@]}"; do echo "mount -t hostfs -o $(q "$d") hostfs $(q "$d") || echo 'guest: cannot mount $d rw' >&2"; done
  echo 'cat /proc/uptime > "$OUT/booted"'
  echo 'for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do'
  echo '  $BB insmod "$MOD/$m" 2>>"$OUT/setup.err" || echo "guest: insmod $m failed" >>"$OUT/setup.err"'
  echo 'done'
  echo "IP=$(q "$ipbin")"
  echo '$IP link set lo up 2>/dev/null'
  echo '$IP link add dev vcan0 type vcan 2>>"$OUT/setup.err" && $IP link set vcan0 txqueuelen 10000 && $IP link set up vcan0 2>>"$OUT/setup.err" || echo "guest: vcan0 setup failed" >>"$OUT/setup.err"'
  for n in "${env_names[@]}"; do
    if [ -n "${!n+x}" ]; then echo "$n=$(q "${!n}"); export $n"; fi
  done
  echo "cd $(q "$PWD") 2>/dev/null || cd /"
  echo 'date +%s.%N > "$OUT/started"'
  echo "($cmdline) < /dev/null > \"\$OUT/output.log\" 2>&1"
  echo 'echo $? > "$OUT/rc.tmp"; mv "$OUT/rc.tmp" "$OUT/rc"'
  echo 'sync; $BB poweroff -f'
} > "$work/init"
chmod +x "$work/init"

t0=$(date +%s.%N)
echo "$me: no CAN in the host kernel; booting user-mode-linux ($uml, modules $(basename "$moddir"))" >&2
LD_PRELOAD=$preload TMPDIR=/dev/shm timeout --kill-after=5 "$timeout_s" "$uml" \
  mem="${mem_mb}M" rootfstype=hostfs rootflags=/ ro init="$work/init" \
  umid="fmphil$$" uml_dir="$work/uml" con=null con0=fd:0,fd:1 \
  < /dev/null > "$work/console.log" 2>&1 &
upid=$!
touch "$out/output.log"
tail -n +1 -s 0.2 -F --pid=$upid "$out/output.log" 2> /dev/null &
tpid=$!
wait $upid
urc=$?
wait $tpid 2> /dev/null
t1=$(date +%s.%N)

if [ -s "$out/setup.err" ]; then sed "s/^/$me: guest setup: /" "$out/setup.err" >&2; fi
if [ -f "$out/rc" ]; then
  rc=$(cat "$out/rc")
  boot=$(awk -v a="$t0" -v b="$(cat "$out/started" 2> /dev/null || echo "$t0")" 'BEGIN{printf "%.2f", b-a}')
  total=$(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.2f", b-a}')
  echo "$me: guest boot to command start ${boot} s, total ${total} s; command exit status $rc" >&2
  [ $keep -eq 1 ] && echo "$me: work directory kept: $work" >&2
  cleanup
  exit "$rc"
fi
keep=1
if [ $urc -eq 124 ] || [ $urc -eq 137 ]; then
  echo "$me: the guest run timed out after $timeout_s s (console and init kept in $work)" >&2
  tail -n 20 "$work/console.log" | sed "s/^/$me: console: /" >&2
  exit 124
fi
echo "$me: the guest did not report an exit status (UML exit $urc); console and init kept in $work" >&2
grep -v '^\s*\[<' "$work/console.log" | tail -n 25 | sed "s/^/$me: console: /" >&2
exit 125
