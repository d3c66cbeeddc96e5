#!/usr/bin/env bash
# Runs every fuzz_* binary of a fuzz build for a bounded total time, from the
# seed corpus in tests/fuzz/corpus/<name> when present. Fails on any finding.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/fuzz}
total=${2:-60}
mapfile -t targets < <(find "$build" -maxdepth 3 -type f -name 'fuzz_*' -perm -u+x | sort)
if [ ${#targets[@]} -eq 0 ]; then
  echo "run_fuzzers: no fuzz_* targets in $build" >&2
  exit 1
fi
per=$(( total / ${#targets[@]} ))
[ "$per" -ge 5 ] || per=5
for t in "${targets[@]}"; do
  name=$(basename "$t")
  work=$(mktemp -d)
  seeds=()
  [ -d "tests/fuzz/corpus/$name" ] && seeds=("tests/fuzz/corpus/$name")
  echo "run_fuzzers: $name for ${per}s"
  "$t" -max_total_time="$per" -print_final_stats=1 -artifact_prefix="$work/" "$work" "${seeds[@]}" 2>&1 | tail -n 12
  if ls "$work"/crash-* "$work"/leak-* "$work"/timeout-* >/dev/null 2>&1; then
    echo "run_fuzzers: $name found a problem; artifacts in $work" >&2
    exit 1
  fi
done
echo "run_fuzzers: ${#targets[@]} targets, nothing found"
