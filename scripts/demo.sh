#!/usr/bin/env bash
# The README's main job: installs what is needed, builds, and runs the whole
# simulated system on this machine (scripts/main_job.sh says what that is
# today). Extra arguments go to scripts/main_job.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
echo "demo: building (first time: several minutes on 2 cores)"
scripts/build.sh release >/tmp/tt-demo-build.log 2>&1 || {
  tail -40 /tmp/tt-demo-build.log >&2
  echo "demo: build failed; full log in /tmp/tt-demo-build.log" >&2
  exit 1
}
exec scripts/main_job.sh "$@"
