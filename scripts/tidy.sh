#!/usr/bin/env bash
# clang-tidy over our sources with the repo's .clang-tidy, using the release
# build's compile_commands.json (run scripts/build.sh release first).
set -euo pipefail
cd "$(dirname "$0")/.."
db=build/release
[ -f "$db/compile_commands.json" ] || { echo "tidy: run scripts/build.sh release first" >&2; exit 1; }
mapfile -t files < <(git ls-files '*.cpp' | grep -v '^tests/fuzz/' )
if [ $# -gt 0 ]; then files=("$@"); fi
run-clang-tidy-14 -quiet -p "$db" "${files[@]}" 2>/dev/null || clang-tidy -p "$db" --quiet "${files[@]}"
