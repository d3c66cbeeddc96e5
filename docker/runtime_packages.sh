#!/usr/bin/env bash
# Prints, one per line, the Debian packages that provide the shared libraries
# the given executables load (ldd -> dpkg -S), so a final image installs
# exactly what the binaries need and nothing that was only needed to build.
# Fails if a library belongs to no package or a -dev package would be needed.
#   docker/runtime_packages.sh build/release/motion_node/app/motion_node ...
set -euo pipefail
[ $# -gt 0 ] || { echo "usage: $0 EXECUTABLE..." >&2; exit 2; }

declare -A packages=()
for exe in "$@"; do
  [ -x "$exe" ] || { echo "runtime_packages: '$exe' is not an executable file" >&2; exit 1; }
  # Lines look like "libfoo.so.1 => /usr/lib/x86_64-linux-gnu/libfoo.so.1 (0x...)".
  while read -r lib; do
    owner=$(dpkg -S "$lib" 2>/dev/null || dpkg -S "$(realpath "$lib")" 2>/dev/null) || {
      echo "runtime_packages: no Debian package owns '$lib' (needed by $exe)" >&2
      exit 1
    }
    # "libfoo1:amd64: /usr/lib/..." -> "libfoo1" (the first owner if several).
    pkg=${owner%%:*}
    pkg=${pkg%%,*}
    packages[$pkg]=1
  done < <(ldd "$exe" | awk '/=> \// {print $3}')
done

for pkg in "${!packages[@]}"; do
  case "$pkg" in
    *-dev) echo "runtime_packages: '$pkg' is a -dev package; link statically or fix the build" >&2; exit 1 ;;
  esac
  echo "$pkg"
done | sort
