#!/bin/sh
# Runs a node script of the suite's independent checks. node and the pinned npm clients (tests/js, installed by
# scripts/install-deps.sh) are part of the suite: without them this fails and says why, it never skips.
# usage: run_node.sh <node> <tests/js dir> <script.mjs> [args...]
node=$1 jsdir=$2
shift 2
if [ ! -x "$node" ]; then
  echo "FAIL: node not found (scripts/install-deps.sh installs it)"
  exit 1
fi
if [ ! -d "$jsdir/node_modules" ]; then
  echo "FAIL: $jsdir/node_modules is missing (scripts/install-deps.sh runs npm ci there)"
  exit 1
fi
exec "$node" "$@"
