#!/bin/sh
# The lockstep repeatability check of docs/results/identity.md: experiments/7.5/stct.yaml run twice through
# `ntv launch` while two busy loops keep both CPUs loaded, then the two plant.csv compared byte for byte.
# Usage: scripts/identity_under_load.sh [BUILD_DIR] [OUT_DIR] [EXTRA --set ARGS...]
set -eu
build=${1:-build}
out=${2:-/tmp/identity_under_load}
shift 2 2>/dev/null || shift $#
here=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$out"
mkdir -p "$out"
spin() { sh -c 'while :; do :; done' > /dev/null 2>&1 & echo $!; }
s1=$(spin)
s2=$(spin)
trap 'kill "$s1" "$s2" 2>/dev/null || true' EXIT INT TERM
for run in a b; do
  start=$(date +%s.%N)
  "$build/bin/ntv" launch "$here/experiments/7.5/stct.yaml" --run-dir "$out/$run" --no-plot --quiet "$@" \
    > "$out/$run.log" 2>&1 || echo "run $run: ntv launch exited $?"
  end=$(date +%s.%N)
  echo "run $run: $(echo "$end - $start" | bc) s wall; load $(cut -d' ' -f1-3 /proc/loadavg)"
  grep -o '"estimate_timeouts":[0-9]*\|"slow_estimates":[0-9]*\|"timing_dependent":[a-z]*' \
    "$out/$run/controller_summary.json" | tr '\n' ' '
  echo
done
if cmp "$out/a/plant.csv" "$out/b/plant.csv"; then
  echo "plant.csv identical ($(wc -l < "$out/a/plant.csv") lines)"
else
  echo "plant.csv DIFFERS"
  exit 1
fi
