#!/usr/bin/env bash
# One command for a fresh Debian 12 machine: install what is missing, build, and run the default scenario
# (scenarios/default.yaml) through the launcher: the thesis's adaptive law (6.12-6.13) tracking
# q_d = 1 + sin(2 pi 0.5 t) on the two-link arm of Appendix A (Section 6.5.3, slow tracking), sampled at the
# thesis's 500 Hz, with the Bullet plant, the controller and the recorder as separate processes over DDS.
# Writes runs/default-<date>-<time>/ (summary.json, run.png, recording.mcap, logs). Extra arguments go to
# `ntv launch` (for example --set duration=20).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
# Only what the default scenario runs: the front tool and the three nodes (not the tests and benchmarks).
NTVARM_TARGETS="ntv plant_node controller_node recorder" "$root/scripts/build.sh"
cd "$root"
summary="$(build/bin/ntv launch scenarios/default.yaml "$@")"
/usr/bin/python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); t = s["tracking"]
print("max |e| after", t["transient_s"], "s [rad]:", t["max_abs_error"], " RMS:", t["rms_error"])
print("torque RMS [N m]:", t["torque_rms"], " commands applied:", s["plant"]["commands_applied"], " rejected:", s["rejected_commands"])' "$summary"
echo "$(dirname "$summary")/run.png"
