#!/bin/sh
# Runs inside user-mode Linux (scripts/uml_run.sh) with vcan0 up: records the
# bus with candump -L, starts drive_emulator (7 drives) and then motion_node
# with the servo loop streaming can.yaml's test trajectory on vcan0; the
# host-side test (servo_vcan_test.cpp) checks the log.
#   uml_servo_session.sh MOTION_NODE DRIVE_EMULATOR CONFIG_DIR LOG OUTPUT
set -u
motion=$1
emulator=$2
config_dir=$3
log=$4
output=$5

ip link set lo up 2>/dev/null  # motion_node's link consumer listens on loopback
candump -L vcan0 >"$log" &
dump=$!
sleep 0.3
"$emulator" --config "$config_dir/drive_emulator.yaml" --interface vcan0 --status-period 0 \
  --duration 120 >"$output.emulator" 2>&1 &
emu=$!
# Wait (up to 30 s: the guest may be slow) for the emulator's boot-ups.
i=0
while [ $i -lt 300 ]; do
  if grep -q ' 707#00' "$log"; then break; fi
  sleep 0.1
  i=$((i + 1))
done
"$motion" --config-dir "$config_dir" --can-bus socketcan --can-if vcan0 --servo-test-trajectory \
  --duration 12 --stats-interval 0 --print-every 0 --port 0 >"$output" 2>&1
status=$?
sleep 0.1
kill $emu 2>/dev/null
wait $emu 2>/dev/null
kill $dump
wait $dump 2>/dev/null
exit $status
