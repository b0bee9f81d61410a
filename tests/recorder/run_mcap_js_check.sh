#!/bin/sh
# CTest driver of the reference-reader check: installs @mcap/core and @mcap/support into the build tree,
# writes the samples, runs the check. Exits 77 (CTest skip) when node/npm or the npm registry is unavailable.
# usage: run_mcap_js_check.sh <mcap_js_sample> <check_mcap_js.mjs> <npm prefix dir> <work dir> <node> <npm>
set -u
sample=$1 script=$2 npmdir=$3 workdir=$4 node=$5 npm=$6
if [ ! -x "$node" ] || [ ! -x "$npm" ]; then
  echo "node or npm not found: skipping"
  exit 77
fi
mkdir -p "$npmdir" "$workdir"
if [ ! -d "$npmdir/node_modules/@mcap/core" ] || [ ! -d "$npmdir/node_modules/@mcap/support" ]; then
  if ! timeout 240 "$npm" install --prefix "$npmdir" --no-audit --no-fund --loglevel=error \
      --fetch-retries=1 --fetch-timeout=30000 @mcap/core @mcap/support; then
    echo "npm install of @mcap/core @mcap/support failed (registry unreachable?): skipping"
    exit 77
  fi
fi
rm -f "$workdir"/sample_*
"$sample" "$workdir" || exit 1
exec "$node" "$script" "$npmdir" "$workdir"
