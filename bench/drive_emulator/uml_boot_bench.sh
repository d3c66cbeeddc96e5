#!/usr/bin/env bash
# Boot-to-poweroff time of user-mode Linux through scripts/uml_run.sh with
# an empty guest command (`true`), N runs; prints a table row (seconds) and
# the load average, which dominates on a shared 2-core machine.
#   bench/drive_emulator/uml_boot_bench.sh [N]
set -euo pipefail
cd "$(dirname "$0")/../.."
n=${1:-5}
times=()
for ((i = 1; i <= n; i++)); do
  start=$(date +%s.%N)
  scripts/uml_run.sh --timeout 120 true 2>/dev/null || { echo "uml_run.sh failed (exit $?)" >&2; exit 1; }
  end=$(date +%s.%N)
  times+=("$(awk "BEGIN{printf \"%.2f\", $end - $start}")")
  echo "run $i: ${times[-1]} s" >&2
done
sorted=$(printf '%s\n' "${times[@]}" | sort -n)
min=$(echo "$sorted" | head -n1)
max=$(echo "$sorted" | tail -n1)
median=$(echo "$sorted" | awk '{a[NR]=$1} END{print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}')
echo "| runs | min s | median s | max s | load average (1 min) at end |"
echo "|---|---|---|---|---|"
echo "| $n | $min | $median | $max | $(cut -d' ' -f1 /proc/loadavg) |"
