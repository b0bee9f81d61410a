#!/bin/sh
# CTest driver of the omgidl check: records a short lockstep run (plant_node + ntvarm_pd_peer) from the bus with
# `recorder record`, exports it to CSV with `recorder export`, and has the reference TypeScript implementation
# (@mcap/core + @foxglove/omgidl-parser + @foxglove/omgidl-serialization, pinned in tests/js) decode every message with the schema embedded in the file and compare it with the export.
# The npm clients are pinned in tests/js (scripts/install-deps.sh); without them the check fails, never skips.
# usage: run_omgidl_check.sh <bin dir> <check_omgidl_js.mjs> <tests/js dir> <work dir> <node>
set -u
bindir=$1 script=$2 jsdir=$3 workdir=$4 node=$5
mkdir -p "$workdir"

# A private domain (ports 7400 + 250 * id, ids 1..230), held as transport::test_domain_id holds one: an flock
# on $TMPDIR/ntvarm-test-domains/<id>.lock, on descriptor 9, kept until this shell ends.
if [ -n "${NTVARM_DOMAIN_ID:-}" ]; then
  domain=$NTVARM_DOMAIN_ID
else
  locks="${TMPDIR:-/tmp}/ntvarm-test-domains"
  mkdir -p "$locks" && chmod 1777 "$locks" 2>/dev/null
  start=$(( $$ % 230 )) domain="" i=0
  while [ $i -lt 230 ]; do
    d=$(( 1 + (start + i) % 230 ))
    exec 9>"$locks/$d.lock"
    if flock -n 9; then domain=$d; break; fi
    i=$((i + 1))
  done
  [ -n "$domain" ] || { echo "FAIL: no free test domain in $locks"; exit 1; }
fi
rm -rf "$workdir/csv" "$workdir"/bus.mcap "$workdir"/*.log
wait_log() {  # file text seconds
  i=0
  while ! grep -q "$2" "$1" 2>/dev/null; do
    i=$((i + 1))
    [ $i -gt $(( $3 * 20 )) ] && return 1
    sleep 0.05
  done
}
"$bindir/recorder" record --domain "$domain" --output "$workdir/bus.mcap" >"$workdir/record.out" 2>"$workdir/record.log" &
rec=$!
wait_log "$workdir/record.log" "recording domain" 20 || { echo "recorder did not start"; kill $rec; exit 1; }
# Readiness by identity, as tests/recorder_dds/recorder_harness.hpp starts a recorded lockstep run: the plant
# takes step 0 only once the peer and the recorder are READY and its state writer matched both readers and its
# command reader the peer's writer, and the peer answers only once the plant's and the recorder's command
# readers are matched; so the recording holds every state and every command of the run.
"$bindir/ntvarm_pd_peer" --domain "$domain" --setpoint 0.7,0.4 --idle-exit 2 --command-readers plant,recorder \
  >"$workdir/peer.out" &
peer=$!
"$bindir/plant_node" --domain "$domain" --name plant --peers pd_peer,recorder --state-readers pd_peer,recorder \
  --command-writers pd_peer --duration 0.3 --q0 0.2,-0.3 --log-level warn >"$workdir/plant.out" || {
  echo "plant_node failed"; kill $rec $peer; exit 1; }
wait $peer
# The plant waited for its last samples to be acknowledged; the recorder has them.
sleep 0.3
kill -INT $rec
wait $rec || { echo "recorder failed:"; cat "$workdir/record.log"; exit 1; }
"$bindir/recorder" export "$workdir/bus.mcap" --csv "$workdir/csv" || { echo "export failed"; exit 1; }
exec "$(dirname "$0")/../recorder/run_node.sh" "$node" "$jsdir" "$script" "$jsdir" "$workdir/bus.mcap" "$workdir/csv"
