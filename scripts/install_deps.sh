#!/usr/bin/env bash
# Installs every build, test and run-time dependency from Debian 12 packages.
# Idempotent: a second run installs nothing. Fails with a clear message when
# it cannot (not root and no sudo, no network to the package mirrors).
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git clang clang-format clang-tidy libclang-rt-14-dev
  # libraries
  libopencv-dev libeigen3-dev libboost-dev libboost-system-dev libssl-dev
  protobuf-compiler libprotobuf-dev libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev opencv-doc
  # the URDF checked by the ecosystem's tools (check_urdf; KDL through kdl_parser)
  liburdfdom-tools liburdfdom-dev libkdl-parser-dev libtinyxml-dev
  # plots
  gnuplot-nox
  # two-host tests, CAN under user-mode Linux, compose validation
  iproute2 user-mode-linux kmod can-utils docker-compose
  # the link's lab certificates (scripts/make_lab_certs.sh)
  openssl
  # the rally viewer's browser test (tools/viewer, tests/viewer)
  chromium
)
# npm bundles the rally viewer (tools/viewer) and installs the MCAP export's
# writer (tools/export_mcap): Debian's npm unless node already brought its own.
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages are installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    SUDO="sudo -n"
  else
    echo "install_deps: need root (or password-less sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
fi

echo "install_deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
if ! $SUDO apt-get update -q >/tmp/tt-apt-update.log 2>&1; then
  echo "install_deps: 'apt-get update' failed (no network to Debian's mirrors?); see /tmp/tt-apt-update.log" >&2
  tail -5 /tmp/tt-apt-update.log >&2
  exit 1
fi
if ! $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}" >/tmp/tt-apt-install.log 2>&1; then
  echo "install_deps: 'apt-get install' failed; see /tmp/tt-apt-install.log" >&2
  tail -20 /tmp/tt-apt-install.log >&2
  exit 1
fi
echo "install_deps: done"
