#!/bin/sh
# Runs inside user-mode Linux (scripts/uml_run.sh) with vcan0 up: measures the
# guest's system-call and wake-up cost (uml_guest_probe), records the bus
# with can_record (candump -L format, read in bursts) and the first
# CANDUMP_FRAMES frames with candump itself, starts drive_emulator (7 drives)
# and then motion_node with the servo loop streaming can.yaml's test
# trajectory on vcan0; the host-side test (servo_vcan_test.cpp) checks the logs.
#   uml_servo_session.sh MOTION_NODE DRIVE_EMULATOR CAN_RECORD PROBE CONFIG_DIR LOG OUTPUT CANDUMP_FRAMES
set -u
motion=$1
emulator=$2
recorder=$3
probe=$4
config_dir=$5
log=$6
output=$7
candump_frames=$8

ip link set lo up 2>/dev/null  # motion_node's link consumer listens on loopback
"$probe" 300 >"$output.probe" 2>&1
# candump wakes up for every frame (three or four system calls each, tens of
# microseconds apiece in this guest): it records the start-up only and exits
# after CANDUMP_FRAMES frames; can_record records the whole run.
# can_record is the witness of the run: above every other task in the guest
# (a burst of a few system calls every 20 ms) and with seconds of socket
# buffer, so neither a busy guest nor a stalled host makes it lose a frame.
"$recorder" --interface vcan0 --output "$log" --read-period-ms 20 --sched-fifo 90 \
  --buffer-bytes 16777216 2>"$output.record" &
rec=$!
candump -L -n "$candump_frames" vcan0 >"$log.candump" &
dump=$!
sleep 0.3
# The drives and the servo thread (can.yaml's realtime.sched_fifo in the
# test's copy) run at SCHED_FIFO: the guest's one CPU serves them first and
# motion_node's other threads, candump and can_record in the time left.
"$emulator" --config "$config_dir/drive_emulator.yaml" --interface vcan0 --status-period 0 \
  --sched-fifo 70 --duration 120 >"$output.emulator" 2>&1 &
emu=$!
# Wait (up to 30 s: the guest may be slow) for the emulator's boot-ups.
i=0
while [ $i -lt 300 ]; do
  if grep -q ' 707#00' "$log.candump"; then break; fi
  sleep 0.1
  i=$((i + 1))
done
"$motion" --config-dir "$config_dir" --can-bus socketcan --can-if vcan0 --servo-test-trajectory \
  --duration 12 --stats-interval 0 --print-every 0 --port 0 >"$output" 2>&1
status=$?
sleep 0.1
kill $emu 2>/dev/null
wait $emu 2>/dev/null
kill $rec
wait $rec
rec_status=$?
kill $dump 2>/dev/null
wait $dump 2>/dev/null
if [ $status -eq 0 ] && [ $rec_status -ne 0 ]; then
  echo "uml_servo_session: can_record exited $rec_status: $(cat "$output.record")" >&2
  exit 3
fi
exit $status
