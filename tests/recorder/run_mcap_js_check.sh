#!/bin/sh
# CTest driver of the reference-reader check: writes the samples with our writer, then has @mcap/core and
# @mcap/support (pinned in tests/js) read them. Fails, never skips, without node or the npm clients.
# usage: run_mcap_js_check.sh <mcap_js_sample> <check_mcap_js.mjs> <tests/js dir> <work dir> <node>
set -u
sample=$1 script=$2 jsdir=$3 workdir=$4 node=$5
mkdir -p "$workdir"
rm -f "$workdir"/sample_*
"$sample" "$workdir" || exit 1
exec "$(dirname "$0")/run_node.sh" "$node" "$jsdir" "$script" "$jsdir" "$workdir"
