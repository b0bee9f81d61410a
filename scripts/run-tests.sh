#!/usr/bin/env bash
# One command for a fresh Debian 12 machine: install what is missing, build, run the whole test suite.
#   scripts/run-tests.sh [ctest arguments, e.g. -L dynamics]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
cd "$root/build"
ctest --output-on-failure -j "${NTVARM_TEST_JOBS:-2}" "$@"
