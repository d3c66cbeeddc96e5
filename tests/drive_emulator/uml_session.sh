#!/bin/sh
# Runs inside user-mode Linux (scripts/uml_run.sh) with vcan0 up: starts
# drive_emulator for nodes 1 and 2, talks NMT, SDO and SYNC to it with
# cansend, and records the bus with candump -L into LOG for the host-side
# checks of uml_vcan_test.cpp.
#   uml_session.sh EMULATOR CONFIG LOG
set -u
emulator=$1
config=$2
log=$3

candump -L vcan0 >"$log" &
dump=$!
sleep 0.3
"$emulator" --config "$config" --nodes 1,2 --status-period 0 --duration 60 \
  --inject kind=fault,node=2,at_s=600,code=0x4310 &
emu=$!

# Wait (up to 30 s: the guest may be slow) for both boot-up messages.
i=0
while [ $i -lt 300 ]; do
  if grep -q ' 701#00' "$log" && grep -q ' 702#00' "$log"; then break; fi
  sleep 0.1
  i=$((i + 1))
done
if [ $i -ge 300 ]; then
  echo "uml_session: no boot-up from the emulator" >&2
  kill $emu $dump
  exit 1
fi

send() { cansend vcan0 "$1"; sleep 0.05; }
send 601#4000100000000000          # upload 0x1000 device type (expedited)
send 601#4008100000000000          # upload 0x1008 device name (segmented)
send 601#6000000000000000
send 601#7000000000000000
send 601#6000000000000000
send 601#7000000000000000
send 601#4034120000000000          # upload 0x1234: no such object -> abort
send 601#2B17100032000000          # 0x1017 heartbeat 50 ms (expedited download)
send 601#2F60600008000000          # 0x6060 = 8 CSP
send 601#4061600000000000          # read back 0x6061
send 000#0100                      # NMT start all
sleep 0.2
send 080#
send 080#
send 080#
send 000#8102                      # NMT reset node 2
# The emulator handles frames in order: once node 2's second boot-up is in
# the log, every earlier request has been answered (a slow guest may take a
# while).
i=0
while [ $i -lt 300 ] && [ "$(grep -c ' 702#00' "$log")" -lt 2 ]; do
  sleep 0.1
  i=$((i + 1))
done
sleep 0.1
kill $emu
wait $emu
status=$?
sleep 0.1
kill $dump
# drive_emulator exits 0 on SIGTERM after its summary.
exit $status
