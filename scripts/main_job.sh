#!/usr/bin/env bash
# The main job of today (scripts/demo.sh installs and builds, then calls this;
# this script builds nothing). On this machine it starts motion_node and a
# producer -- tt_replay streaming a generated serve trajectory -- and prints
# what motion_node received, the clock offset it estimated and its link
# statistics.
#   scripts/main_job.sh [--build DIR] [--seed N] [--loops N] [--port P] [--speed F]
set -euo pipefail
cd "$(dirname "$0")/.."

build=build/release
seed=1
loops=3
port=47800
speed=1
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --loops) loops=$2; shift 2 ;;
    --port) port=$2; shift 2 ;;
    --speed) speed=$2; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "main_job: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done

motion=$build/motion_node/app/motion_node
replay=$build/tools/replay/tt_replay
for b in "$motion" "$replay"; do
  if [ ! -x "$b" ]; then
    echo "main_job: $b is missing; build first (scripts/build.sh release)" >&2
    exit 1
  fi
done

work=$(mktemp -d)
fifo=$work/motion.out
mkfifo "$fifo"
motion_pid=""
cleanup() {
  if [ -n "$motion_pid" ] && kill -0 "$motion_pid" 2>/dev/null; then kill -TERM "$motion_pid" || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

echo "main_job: motion_node on 127.0.0.1:$port, tt_replay streaming generated serve (seed $seed) x$loops"
"$motion" --config-dir config --port "$port" --print-every 20 --stats-interval 1 \
  --record "$work/received.tt" >"$fifo" 2>&1 &
motion_pid=$!
sed -u 's/^/[motion_node] /' <"$fifo" &
printer_pid=$!

# The replay client waits for motion_node (reconnecting with backoff) itself.
set +e
"$replay" --config-dir config --port "$port" --generate-serve --seed "$seed" --loops "$loops" \
  --speed "$speed" --print-every 40 --wait 10 2>&1 | sed -u 's/^/[tt_replay]   /'
replay_status=${PIPESTATUS[0]}
set -e

sleep 0.3  # let motion_node take the last observations in
kill -TERM "$motion_pid"
wait "$motion_pid"
motion_status=$?
motion_pid=""
wait "$printer_pid" || true

if [ "$replay_status" -ne 0 ] || [ "$motion_status" -ne 0 ]; then
  echo "main_job: FAILED (tt_replay exit $replay_status, motion_node exit $motion_status)" >&2
  exit 1
fi
echo "main_job: done"
