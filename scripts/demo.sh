#!/usr/bin/env bash
# The README's main job: installs what is needed, builds (build/release), and
# runs the whole simulated robot on this machine: world_sim, motion_node,
# vision_node (and the drive emulator on vcan0 where the machine has it) as
# separate processes for 50 serves, then the summary and the PNG plots
# (scripts/main_job.sh; docs/world.md). Extra arguments go to
# scripts/main_job.sh, e.g. `scripts/demo.sh --serves 10`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
echo "demo: building (first time: several minutes on 2 cores)"
scripts/build.sh release >/tmp/tt-demo-build.log 2>&1 || {
  tail -40 /tmp/tt-demo-build.log >&2
  echo "demo: build failed; full log in /tmp/tt-demo-build.log" >&2
  exit 1
}
TT_BUILD_DIR=build/release exec scripts/main_job.sh "$@"
