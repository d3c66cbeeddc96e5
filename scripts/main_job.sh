#!/usr/bin/env bash
# The README's main job: the whole simulated robot as separate processes on
# this machine, each started as a user would start it (docs/world.md):
#
#   world_sim serve      draws N incoming balls (a seeded sample of real rally
#                        balls, or the aimed launcher), writes serves.csv and
#                        truth.csv
#   drive_emulator       the 7 drives on vcan0, when this machine has vcan0;
#                        otherwise motion_node emulates them on its in-process
#                        simulated bus (the summary says which bus ran)
#   motion_node          --pipeline: link, estimator, return planning, strokes,
#                        the 3 ms servo loop over CAN; feedback, ball and
#                        statistics logs
#   vision_node          --source world: the synthetic stereo cameras render
#                        the true ball in real time, detect, triangulate,
#                        publish to motion_node; writes world_epoch_ns.txt
#   world_sim score      the racket-ball contact from the logged drive
#                        feedback, the summary and PNG plots
#   tt_export_urdf       the arm of the robot.yaml that ran, as DIR/arm.urdf
#                        (for RViz, KDL, the browser viewer)
#
#   scripts/main_job.sh [--serves N] [--seed S] [--balls FILE | --launcher]
#                       [--same-physics] [--out DIR] [--netns [--plaintext] | --uml]
#                       [--can auto|sim|vcan] [--rt-priority P|none] [--port P]
#                       [--servo-recovery manual|automatic] [--camera-drop P]
#                       [--plot-serve I]
#
# --serves N     serves (default 50; one every serve_interval_s of config/world.yaml)
# --seed S       world seed (default: config/world.yaml's): which balls are drawn
# --balls FILE   ball-state JSON of real rally balls (default: config/world.yaml's
#                balls_file; when that file is absent, the aimed launcher with a warning)
# --launcher     the aimed launcher of config/world.yaml's serve: section
# --same-physics the balls fly with ball.yaml's model, the robot's own, instead
#                of the world's physics: section with its per-ball variation
#                (world_sim serve and score; the world before issue 12)
# --out DIR      output folder (default out/rally); logs in DIR/logs
# --netns        vision_node and motion_node in two network namespaces
#                (scripts/netns_pair.sh; needs root), as on two hosts: the link
#                runs TLS 1.3 with mutual certificates (scripts/make_lab_certs.sh
#                makes a lab CA and the node certificates in DIR/tls, and each
#                side's link.yaml copy turns TLS on and pins its peer)
# --plaintext    with --netns: the link without TLS
# --uml          the whole rally inside user-mode Linux (scripts/uml_run.sh
#                --realtime, DESIGN.md section 9): vcan0 there, so the drive
#                emulator runs as its own process on it (implies --can vcan)
# --can MODE     auto (vcan0 if present, else sim), sim, or vcan (fail without vcan0)
# --rt-priority  SCHED_FIFO priority of motion_node and drive_emulator (chrt -f;
#                default 50 where permitted, as on the robot's motion PC;
#                none: ordinary scheduling, so a loaded host delays TPDOs and the
#                servo's safety stop may end the play)
# --servo-recovery  after a safety stop (motion_node --servo-recovery): automatic
#                (default here: fault reset, enable, ramp to ready, play on) or
#                manual (config/can.yaml's default for real drives: stay stopped);
#                motion_node runs with the shipped config/can.yaml either way
# --camera-drop P  each camera frame lost with probability P (vision_node --drop)
# Binaries come from $TT_BUILD_DIR (default build/release); this script
# builds nothing (scripts/demo.sh builds, then calls it).
set -euo pipefail
cd "$(dirname "$0")/.."
all_args=("$@")

build=${TT_BUILD_DIR:-build/release}
serves=50
seed=""
out=out/rally
netns=0
plaintext=0
uml=0
can_mode=auto
port=47800
plot_serve=""
balls=""
launcher=0
same_physics=()
rt_priority=50
recovery=automatic
camera_drop=()
while [ $# -gt 0 ]; do
  case "$1" in
    --serves) serves=${2:?--serves needs a number}; shift 2 ;;
    --seed) seed=${2:?--seed needs a number}; shift 2 ;;
    --out) out=${2:?--out needs a folder}; shift 2 ;;
    --balls) balls=${2:?--balls needs a file}; shift 2 ;;
    --launcher) launcher=1; shift ;;
    --uml) uml=1; shift ;;
    --same-physics) same_physics=(--same-physics); shift ;;
    --netns) netns=1; shift ;;
    --plaintext) plaintext=1; shift ;;
    --can) can_mode=${2:?--can needs auto, sim or vcan}; shift 2 ;;
    --port) port=${2:?--port needs a number}; shift 2 ;;
    --plot-serve) plot_serve=${2:?--plot-serve needs a serve index}; shift 2 ;;
    --rt-priority) rt_priority=${2:?--rt-priority needs 1..99 or none}; shift 2 ;;
    --camera-drop) camera_drop=(--drop "${2:?--camera-drop needs a probability}"); shift 2 ;;
    --servo-recovery) recovery=${2:?--servo-recovery needs manual or automatic}; shift 2 ;;
    -h|--help) sed -n '2,53p' "$0"; exit 0 ;;
    *) echo "main_job: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$serves" =~ ^[1-9][0-9]*$ ]] || { echo "main_job: --serves '$serves' is not a positive integer" >&2; exit 2; }
[ -z "$seed" ] || [[ "$seed" =~ ^[0-9]+$ ]] || { echo "main_job: --seed '$seed' is not a non-negative integer" >&2; exit 2; }
case "$recovery" in manual|automatic) ;; *) echo "main_job: --servo-recovery '$recovery': manual or automatic" >&2; exit 2 ;; esac
[[ "$port" =~ ^[0-9]+$ ]] && [ "$port" -ge 1 ] && [ "$port" -le 65535 ] ||
  { echo "main_job: --port '$port' is not a port number" >&2; exit 2; }
case "$can_mode" in auto|sim|vcan) ;; *) echo "main_job: --can '$can_mode': auto, sim or vcan" >&2; exit 2 ;; esac
[ "$plaintext" = 0 ] || [ "$netns" = 1 ] || { echo "main_job: --plaintext needs --netns (one host runs the link on loopback without TLS)" >&2; exit 2; }
if [ "$uml" = 1 ]; then
  [ "$netns" = 0 ] || { echo "main_job: --uml and --netns exclude each other" >&2; exit 2; }
  [ "$can_mode" != sim ] || { echo "main_job: --uml runs on vcan0; --can sim contradicts it" >&2; exit 2; }
  # This script again, in the guest (the host's file system is its root, so
  # binaries, configs and outputs are used in place), with loopback up for
  # the link; the guest's time limit is the rally's length and 5 minutes.
  guest_args=()
  for a in "${all_args[@]}"; do [ "$a" = --uml ] || guest_args+=("$a"); done
  interval=$(sed -n 's/^  serve_interval_s: *\([0-9.]*\).*/\1/p' config/world.yaml)
  limit=$(awk -v n="$serves" -v i="$interval" 'BEGIN{printf "%d", n*i + 300}')
  echo "main_job: --uml: the rally inside user-mode Linux on vcan0 (time limit $limit s)"
  # The guest starts with a bare environment: the build folder is passed on.
  exec scripts/uml_run.sh --realtime --mem 2048M --timeout "$limit" -- \
    env TT_BUILD_DIR="$(realpath -m "$build")" bash -c 'ip link set lo up && exec "$0" "$@"' \
    scripts/main_job.sh --can vcan ${guest_args[@]+"${guest_args[@]}"}
fi
if [ -n "$balls" ]; then
  [ "$launcher" = 0 ] || { echo "main_job: --balls and --launcher exclude each other" >&2; exit 2; }
  [ -f "$balls" ] || { echo "main_job: --balls '$balls': no such file" >&2; exit 2; }
  balls=$(realpath "$balls")  # world_sim runs from the repository root, the user maybe not
fi
# The real-time processes under SCHED_FIFO when this host permits it.
rt=()
if [ "$rt_priority" != none ]; then
  [[ "$rt_priority" =~ ^[0-9]+$ ]] && [ "$rt_priority" -ge 1 ] && [ "$rt_priority" -le 99 ] ||
    { echo "main_job: --rt-priority '$rt_priority': 1..99 or none" >&2; exit 2; }
  if chrt -f "$rt_priority" true 2>/dev/null; then
    rt=(chrt -f "$rt_priority")
  else
    echo "main_job: SCHED_FIFO not permitted here (needs CAP_SYS_NICE): ordinary scheduling" >&2
  fi
fi
scheduling=${rt[*]:-ordinary scheduling}

world_sim=$build/sim/world/world_sim
motion=$build/motion_node/app/motion_node
vision=$build/vision_node/app/vision_node
emulator=$build/sim/drive_emulator/drive_emulator
export_urdf=$build/tools/export_urdf/tt_export_urdf
for b in "$world_sim" "$motion" "$vision"; do
  [ -x "$b" ] || { echo "main_job: $b is missing; build first (scripts/build.sh release, or set TT_BUILD_DIR)" >&2; exit 1; }
done

# Which CAN bus: vcan0 with the drive emulator as its own process, or the
# simulated bus inside motion_node.
can_bus=sim
if [ "$can_mode" != sim ] && ip link show vcan0 >/dev/null 2>&1; then
  can_bus=vcan0
  [ -x "$emulator" ] || { echo "main_job: $emulator is missing (needed on vcan0)" >&2; exit 1; }
elif [ "$can_mode" = vcan ]; then
  echo "main_job: --can vcan but this machine has no vcan0 (sudo modprobe vcan; sudo ip link add dev vcan0 type vcan; sudo ip link set up vcan0)" >&2
  exit 1
fi

mkdir -p "$out/logs"
out=$(cd "$out" && pwd)
logs=$out/logs
rm -f "$out"/serve_*.png "$out"/arm.urdf "$out"/world_epoch_ns.txt "$out"/feedback.csv "$out"/ball_log.csv \
  "$out"/motion_stats.json "$out"/summary.txt "$out"/outcomes.csv

# The world config, with the seed if one was given (a copy beside the outputs).
world_config=config/world.yaml
if [ -n "$seed" ]; then
  world_config=$out/world.yaml
  sed "s/^  seed: .*/  seed: $seed/" config/world.yaml >"$world_config"
  cp config/ball.yaml config/robot.yaml "$out/"
  # balls_file is relative to config/: keep it pointing at the same file.
  balls_file=$(sed -n 's/^  balls_file: *\([^ #]*\).*/\1/p' config/world.yaml)
  case "$balls_file" in
    /*) ;;
    ?*) sed -i "s|^  balls_file: .*|  balls_file: $(realpath -m "config/$balls_file")|" "$world_config" ;;
  esac
fi
# Where the balls come from, for world_sim serve.
serve_balls=()
if [ -n "$balls" ]; then
  serve_balls=(--balls "$balls")
elif [ "$launcher" = 1 ]; then
  serve_balls=(--launcher)
fi
interval=$(sed -n 's/^  serve_interval_s: *\([0-9.]*\).*/\1/p' config/world.yaml)

# Two network namespaces: motion_node listens on the motion side's address,
# its allowlist holds the vision side's; each side gets its config folder.
motion_config=config  # the shipped files (--netns: a copy with the namespaces' addresses)
# The arm as URDF, from the robot.yaml and drives motion_node runs with
# (before the rally: a robot.yaml it cannot write fails the job at once).
if [ -x "$export_urdf" ]; then
  "$export_urdf" --robot "$motion_config/robot.yaml" --drives "$motion_config/drive_emulator.yaml" \
    --out "$out/arm.urdf" >"$logs/export_urdf.log" 2>&1 ||
    { cat "$logs/export_urdf.log" >&2; echo "main_job: FAILED: tt_export_urdf" >&2; exit 1; }
else
  echo "main_job: $export_urdf is not built (TT_BUILD_TOOLS=OFF?): no arm.urdf" >&2
fi
vision_config=config
motion_host=127.0.0.1
run_motion=()
run_vision=()
netns_up=0
if [ "$netns" = 1 ]; then
  scripts/netns_pair.sh up >"$logs/netns.log" 2>&1 ||
    { cat "$logs/netns.log" >&2; echo "main_job: --netns: scripts/netns_pair.sh up failed" >&2; exit 1; }
  netns_up=1
  motion_host=10.77.0.2
  motion_config=$out/config-motion
  rm -rf "$motion_config"
  cp -r config "$motion_config"
  vision_config=$out/config-vision
  rm -rf "$vision_config"
  cp -r config "$vision_config"
  sed -i -e "s/^    listen_address: .*/    listen_address: $motion_host/" \
    -e "s|^    allowlist: .*|    allowlist: [10.77.0.1/32]|" "$motion_config/link.yaml"
  sed -i "s/^    host: .*/    host: $motion_host/" "$vision_config/link.yaml"
  if [ "$plaintext" = 0 ]; then
    # One lab CA and both node certificates; each side's copy of link.yaml
    # turns TLS on, names its own certificate and pins the other node's.
    for side_config in "$motion_config" "$vision_config"; do
      scripts/make_lab_certs.sh --out "$out/tls" --link-config "$side_config/link.yaml" \
        >>"$logs/certs.log" 2>&1 ||
        { cat "$logs/certs.log" >&2; echo "main_job: --netns: scripts/make_lab_certs.sh failed" >&2; exit 1; }
    done
    echo "main_job: link TLS 1.3 with mutual certificates (lab CA in $out/tls)"
  fi
  run_motion=(ip netns exec tt-motion)
  run_vision=(ip netns exec tt-vision)
fi

pids=()
names=()
vision_pid=""
cleanup() {
  if [ -n "$vision_pid" ] && kill -0 "$vision_pid" 2>/dev/null; then kill -TERM "$vision_pid" 2>/dev/null || true; fi
  for i in "${!pids[@]}"; do
    if kill -0 "${pids[$i]}" 2>/dev/null; then kill -TERM "${pids[$i]}" 2>/dev/null || true; fi
  done
  wait 2>/dev/null || true
  if [ "$netns_up" = 1 ]; then scripts/netns_pair.sh down >>"$logs/netns.log" 2>&1 || true; fi
}
trap cleanup EXIT
trap 'echo "main_job: interrupted" >&2; exit 130' INT TERM

# Fails the job naming the process that died and showing the end of its log.
# A process a supervisor restarted (scripts/soak.sh kills motion_node and
# starts it again) is known by its pid file: "restarting" while it is down.
current_pid() { cat "$logs/$1.pid" 2>/dev/null || echo "$2"; }
check_alive() {
  for i in "${!pids[@]}"; do
    local pid
    pid=$(current_pid "${names[$i]}" "${pids[$i]}")
    [ "$pid" != restarting ] || continue
    if ! kill -0 "$pid" 2>/dev/null; then
      local status=0
      [ "$pid" != "${pids[$i]}" ] || wait "$pid" || status=$?
      echo "main_job: FAILED: ${names[$i]} exited (status $status) while the rally ran; last lines of $logs/${names[$i]}.log:" >&2
      tail -15 "$logs/${names[$i]}.log" >&2
      exit 1
    fi
  done
}

start() {  # name, command...
  local name=$1
  shift
  "$@" >"$logs/$name.log" 2>&1 &
  echo $! >"$logs/$name.pid"  # for fault injection (scripts/soak.sh)
  pids+=($!)
  names+=("$name")
}

echo "main_job: $serves serves, world config $world_config, CAN bus ${can_bus/sim/in-process simulated bus}, output $out"
echo "main_job: [1/5] world_sim serve"
"$world_sim" --config "$world_config" serve --serves "$serves" "${serve_balls[@]}" \
  ${same_physics[@]+"${same_physics[@]}"} --out "$out" \
  >"$logs/world_sim_serve.log" 2>&1 ||
  { tail -15 "$logs/world_sim_serve.log" >&2; echo "main_job: FAILED: world_sim serve" >&2; exit 1; }
# The source of the balls, and the launcher fallback's warning if it was taken.
grep -E "real rally balls from|aimed launcher|not found" "$logs/world_sim_serve.log" | sed 's/^.*\] /main_job: /' || true

motion_can=(--can-bus sim)
if [ "$can_bus" = vcan0 ]; then
  echo "main_job: [2/5] drive_emulator on vcan0"
  start drive_emulator "${rt[@]}" "$emulator" --config "$motion_config/drive_emulator.yaml" --interface vcan0 --status-period 10
  sleep 0.5
  check_alive
  motion_can=(--can-bus socketcan --can-if vcan0)
else
  echo "main_job: [2/5] no vcan0: the drives are emulated inside motion_node (--can-bus sim)"
fi

echo "main_job: [3/5] motion_node --pipeline on $motion_host:$port ($scheduling, servo recovery $recovery)"
start motion_node "${run_motion[@]}" "${rt[@]}" "$motion" --config-dir "$motion_config" --port "$port" --pipeline \
  "${motion_can[@]}" --servo-recovery "$recovery" --print-every 0 --stats-interval 10 \
  --feedback-log "$out/feedback.csv" --ball-log "$out/ball_log.csv" --stats-json "$out/motion_stats.json"
# Ready when it listens (the servo start-up comes first).
for _ in $(seq 1 100); do
  grep -q "motion_node: listening" "$logs/motion_node.log" 2>/dev/null && break
  check_alive
  sleep 0.1
done
grep -q "motion_node: listening" "$logs/motion_node.log" ||
  { tail -15 "$logs/motion_node.log" >&2; echo "main_job: FAILED: motion_node did not start listening in 10 s" >&2; exit 1; }

echo "main_job: [4/5] vision_node --source world (real time, about $(awk -v n="$serves" -v i="$interval" 'BEGIN{printf "%.0f", n*i}') s)"
start vision_node "${run_vision[@]}" "$vision" --config-dir "$vision_config" --source world --truth "$out" \
  --motion-host "$motion_host" --motion-port "$port" ${camera_drop[@]+"${camera_drop[@]}"}
vision_pid=${pids[-1]}
unset 'pids[-1]' 'names[-1]'  # its exit is the normal end; the others must live on
for _ in $(seq 1 200); do
  [ -s "$out/world_epoch_ns.txt" ] && break
  kill -0 "$vision_pid" 2>/dev/null || break
  sleep 0.05
done
last_reported=-1
while kill -0 "$vision_pid" 2>/dev/null; do
  check_alive
  if [ -s "$out/world_epoch_ns.txt" ]; then
    k=$(python3 -c "import math,time,sys; e=int(open(sys.argv[1]).read()); print(math.floor((time.monotonic_ns()-e)/1e9/float(sys.argv[2])))" \
      "$out/world_epoch_ns.txt" "$interval" 2>/dev/null || echo -1)
    if [ "$k" -ge 0 ] && [ "$k" -lt "$serves" ] && [ "$k" -ne "$last_reported" ]; then
      obs=$(grep -c ',obs,' "$out/ball_log.csv" 2>/dev/null || true)
      echo "main_job: serve $((k + 1)) of $serves (observations so far: ${obs:-0})"
      last_reported=$k
    fi
  fi
  sleep 0.25
done
vision_status=0
wait "$vision_pid" || vision_status=$?
vision_pid=""
if [ "$vision_status" -ne 0 ]; then
  tail -15 "$logs/vision_node.log" >&2
  echo "main_job: FAILED: vision_node exited with status $vision_status" >&2
  exit 1
fi
check_alive
sleep 0.5  # the last observations and the arm's return to ready

# Stop motion_node (decelerates to hold, writes its logs and statistics), then the drives.
stop_status=0
for i in "${!pids[@]}"; do
  [ "${names[$i]}" = motion_node ] || continue
  pid=$(current_pid motion_node "${pids[$i]}")
  kill -TERM "$pid"
  if [ "$pid" = "${pids[$i]}" ]; then
    wait "$pid" || stop_status=$?
  else  # a restarted motion_node is not this shell's child: wait for it to go
    while kill -0 "$pid" 2>/dev/null; do sleep 0.1; done
  fi
done
for i in "${!pids[@]}"; do
  [ "${names[$i]}" = drive_emulator ] || continue
  kill -TERM "${pids[$i]}"
  wait "${pids[$i]}" || true
done
pids=()
names=()
if [ "$stop_status" -ne 0 ]; then
  tail -15 "$logs/motion_node.log" >&2
  echo "main_job: FAILED: motion_node exited with status $stop_status" >&2
  exit 1
fi
for f in feedback.csv ball_log.csv motion_stats.json world_epoch_ns.txt; do
  [ -s "$out/$f" ] || { echo "main_job: FAILED: $out/$f is missing or empty" >&2; exit 1; }
done

echo "main_job: [5/5] world_sim score"
score_args=(--config "$world_config" score --truth "$out" --feedback "$out/feedback.csv"
  --world-epoch "$out/world_epoch_ns.txt" --motion-stats "$out/motion_stats.json"
  --ball-log "$out/ball_log.csv" --out "$out" ${same_physics[@]+"${same_physics[@]}"})
[ -z "$plot_serve" ] || score_args+=(--plot-serve "$plot_serve")
"$world_sim" "${score_args[@]}" >"$logs/world_sim_score.log" 2>&1 ||
  { tail -20 "$logs/world_sim_score.log" >&2; echo "main_job: FAILED: world_sim score" >&2; exit 1; }

echo
echo "=== rally summary ($out/summary.txt) ==="
cat "$out/summary.txt"
echo
echo "plots:"
ls "$out"/serve_*.png | sed 's/^/  /'
[ ! -f "$out/arm.urdf" ] || echo "arm URDF: $out/arm.urdf"
echo "logs: $logs"
echo "main_job: done"
