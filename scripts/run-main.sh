#!/usr/bin/env bash
# One command for a fresh Debian 12 machine: install what is missing, build, and run the default scenario —
# the thesis's adaptive law (6.12-6.13) tracking q_d = 1 + sin(2 pi 0.5 t) on the two-link arm of Appendix A
# (Section 6.5.3, slow tracking), sampled at the thesis's 500 Hz, with the Bullet plant and the controller as two
# processes in lockstep over DDS. Writes runs/default-<time>/ with the logs, summaries and run.png.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
"$root/scripts/run-scenario.sh" default "$@"
