#!/usr/bin/env bash
# Runs one command inside user-mode Linux (a real kernel with SocketCAN, as a
# normal process) with vcan0 up, and returns the command's exit status.
# The host kernel has no CAN support; this is how tests get a real vcan bus
# (DESIGN.md section 9). The guest's root is the host file system (hostfs),
# so binaries and files of the work tree are used in place.
#
#   scripts/uml_run.sh [--timeout SECONDS] [--mem SIZE] [--realtime] [--] COMMAND [ARGS...]
#
# --realtime pins the guest to one host CPU and runs it at SCHED_FIFO 10
# (when permitted; otherwise it says so and runs normally). UML passes every
# guest system call through ptrace between two host processes: pinned, and
# ahead of the host's ordinary tasks, a call costs about 60-80 us on a loaded
# 2-core host instead of 150-250 us (docs/can.md), which is what lets a 3 ms
# servo cycle run in the guest.
#
# Exit status: the command's status; 77 (ctest's "skipped") when user-mode
# Linux or its CAN modules are not installed; 124 when the guest did not
# finish within the timeout; 125 when the guest booted but never reported.
set -uo pipefail

timeout_s=120
mem=512M
realtime=0
while [ $# -gt 0 ]; do
  case "$1" in
    --timeout) timeout_s=${2:?--timeout needs seconds}; shift 2 ;;
    --mem) mem=${2:?--mem needs a size such as 512M}; shift 2 ;;
    --realtime) realtime=1; shift ;;
    --) shift; break ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    -*) echo "uml_run.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) break ;;
  esac
done
if [ $# -eq 0 ]; then
  echo "uml_run.sh: no command given (usage: uml_run.sh [--timeout S] [--] COMMAND [ARGS...])" >&2
  exit 2
fi
case "$timeout_s" in
  ''|*[!0-9]*) echo "uml_run.sh: --timeout '$timeout_s' is not a whole number of seconds" >&2; exit 2 ;;
esac

# TT_UML_BIN overrides the kernel binary (tests use it to check the skip path).
uml=${TT_UML_BIN:-$(command -v linux.uml || true)}
if [ -z "$uml" ] || [ ! -x "$uml" ]; then
  echo "uml_run.sh: SKIP: linux.uml not found or not executable (install the Debian package user-mode-linux)" >&2
  exit 77
fi
# The guest's uname -r is the UML kernel's version, not the host's: there is
# exactly one modules tree per installed user-mode-linux package.
moddir=$(find /usr/lib/uml/modules -mindepth 1 -maxdepth 1 -type d 2>/dev/null | sort | tail -n 1)
if [ -z "$moddir" ] || [ ! -f "$moddir/kernel/drivers/net/can/vcan.ko" ]; then
  echo "uml_run.sh: SKIP: no vcan.ko under /usr/lib/uml/modules/*/kernel/drivers/net/can" >&2
  exit 77
fi
for tool in ip insmod; do
  if ! PATH="$PATH:/usr/sbin:/sbin" command -v "$tool" >/dev/null; then
    echo "uml_run.sh: SKIP: '$tool' not found (install iproute2 and kmod)" >&2
    exit 77
  fi
done

work=$(mktemp -d "${TMPDIR:-/tmp}/uml_run.XXXXXX")
trap 'rm -rf "$work"' EXIT
status_file="$work/status"
output_file="$work/output"
command_line=$(printf '%q ' "$@")

# The init script is PID 1 of the guest: no shell profile, minimal environment.
cat >"$work/init.sh" <<INIT
#!/bin/sh
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
export HOME=$(printf '%q' "${HOME:-/root}")
export LANG=C.UTF-8
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t tmpfs tmpfs /dev/shm 2>/dev/null
mods=/usr/lib/uml/modules/\$(uname -r)/kernel
ok=1
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  insmod "\$mods/\$m" || ok=0
done
if [ \$ok = 1 ] && ip link add dev vcan0 type vcan && ip link set up vcan0; then
  cd $(printf '%q' "$PWD") && ( $command_line ) >$(printf '%q' "$output_file") 2>&1 </dev/null
  echo \$? >$(printf '%q' "$status_file")
else
  echo "uml_run.sh guest: could not load the CAN modules or create vcan0" >$(printf '%q' "$output_file")
  echo 125 >$(printf '%q' "$status_file")
fi
sync
poweroff -f
INIT
chmod +x "$work/init.sh"

# The host-side prefix for --realtime: the last online CPU, SCHED_FIFO 10.
prefix=""
if [ $realtime = 1 ]; then
  cpu=$(($(nproc) - 1))
  if command -v taskset >/dev/null && taskset -c "$cpu" true 2>/dev/null; then
    prefix="taskset -c $cpu"
  else
    echo "uml_run.sh: note: --realtime could not pin to CPU $cpu (taskset); not pinned" >&2
  fi
  if command -v chrt >/dev/null && chrt -f 10 true 2>/dev/null; then
    prefix="$prefix chrt -f 10"
  else
    echo "uml_run.sh: note: --realtime without SCHED_FIFO (needs CAP_SYS_NICE); normal priority" >&2
  fi
fi

start=$(date +%s.%N)
# UML puts its guest memory in TMPDIR; the console goes to a log so the
# command's own output is printed cleanly afterwards.
TMPDIR="$work" $prefix timeout -k 5 "$timeout_s" "$uml" mem="$mem" root=/dev/root rootfstype=hostfs \
  rootflags=/ rw quiet init="$work/init.sh" con=null con0=null,fd:1 \
  >"$work/console" 2>&1 </dev/null
uml_rc=$?
end=$(date +%s.%N)

[ -f "$output_file" ] && cat "$output_file"
if [ $uml_rc -eq 124 ] || [ $uml_rc -eq 137 ]; then
  echo "uml_run.sh: guest did not finish within ${timeout_s} s; console:" >&2
  tail -n 20 "$work/console" >&2
  exit 124
fi
if [ ! -f "$status_file" ]; then
  echo "uml_run.sh: guest ended without reporting a status (linux.uml exit $uml_rc); console:" >&2
  tail -n 20 "$work/console" >&2
  exit 125
fi
status=$(cat "$status_file")
echo "uml_run.sh: guest command exited $status after $(awk "BEGIN{printf \"%.2f\", $end - $start}") s (boot included)" >&2
exit "$status"
