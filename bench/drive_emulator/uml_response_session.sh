#!/bin/sh
# Inside user-mode Linux (scripts/uml_run.sh): drive_emulator with the 7
# drives of config/drive_emulator.yaml on vcan0, and drive_response_bench as
# the master.
#   uml_response_session.sh BUILD_DIR [drive_response_bench options]
build=$1
shift
"$build/sim/drive_emulator/drive_emulator" --config config/drive_emulator.yaml --status-period 0 \
  --log-level warn &
emu=$!
sleep 2
if ! kill -0 $emu 2>/dev/null; then
  echo "drive_emulator did not start" >&2
  exit 1
fi
"$build/bench/drive_emulator/drive_response_bench" --bus socketcan "$@"
status=$?
kill $emu
wait $emu
exit $status
