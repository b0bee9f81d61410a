#!/usr/bin/env bash
# Configures and builds ntvarm into build/ (Release). Extra arguments go to the cmake configure step.
# NTVARM_TARGETS="a b" builds only those targets (and what they need); NTVARM_JOBS sets the parallel jobs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${NTVARM_JOBS:-$(nproc)}"
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
if [ -n "${NTVARM_TARGETS:-}" ]; then
  # shellcheck disable=SC2086
  cmake --build "$root/build" -j "$jobs" --target ${NTVARM_TARGETS}
else
  cmake --build "$root/build" -j "$jobs"
fi
