#!/bin/sh
# Checks host_tools/hil/run-in-guest.sh itself: the command sees vcan0, its output comes back,
# and its exit status (here 3) becomes the script's. 77 = skipped (no vcan, no UML).
RUN=$1
out=$("$RUN" --timeout 240 -- /bin/sh -c 'ip -d link show vcan0 | grep -q "vcan" && echo guest-sees-vcan0; exit 3')
rc=$?
printf '%s\n' "$out"
[ $rc -eq 77 ] && exit 77
echo "guest_selftest: exit status $rc (want 3)"
[ $rc -eq 3 ] && printf '%s\n' "$out" | grep -q guest-sees-vcan0
