#!/usr/bin/env bash
# Installs the Debian 12 packages ntvarm needs, only those that are missing (idempotent).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libbullet-dev liburdfdom-dev libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev libzstd-dev liblz4-dev liborocos-kdl-dev libssl-dev
  cyclonedds-dev cyclonedds-tools
  clang  # libFuzzer targets (tests/support/libfuzzer.cmake)
  python3 python3-matplotlib python3-numpy
  iproute2
  # This wave: the live view (websocketpp + asio), Python bindings, cluster sweeps, browser tests, MuJoCo peer.
  libwebsocketpp-dev libasio-dev
  pybind11-dev python3-pybind11 python3-dev python3-pytest python3-pandas
  slurm-wlm munge
  chromium
  libmujoco-dev
  valgrind
)
# Node.js and npm are only needed by the tests that check files with the official TypeScript readers; a machine
# may have them from elsewhere than Debian (then Debian's npm package conflicts), so look for the commands.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The independent npm clients the tests check against (tests/js/package-lock.json pins them). They are part of
# the suite, not optional: a failed install stops here with npm's reason.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
js="$root/tests/js"
if [ ! -f "$js/node_modules/.package-lock.json" ] || [ "$js/package-lock.json" -nt "$js/node_modules/.package-lock.json" ]; then
  echo "install-deps: npm ci in tests/js"
  npm ci --prefix "$js" --no-audit --no-fund --loglevel=error
fi
