#!/bin/sh
# CTest driver of the omgidl check: records a short lockstep run (plant_node + ntvarm_pd_peer) from the bus with
# `recorder record`, exports it to CSV with `recorder export`, and has the reference TypeScript implementation
# (@mcap/core + @foxglove/omgidl-parser + @foxglove/omgidl-serialization, installed with npm into the build
# tree) decode every message with the schema embedded in the file and compare it with the export.
# Exits 77 (CTest skip) when node/npm or the npm registry is unavailable.
# usage: run_omgidl_check.sh <bin dir> <check_omgidl_js.mjs> <npm prefix dir> <work dir> <node> <npm>
set -u
bindir=$1 script=$2 npmdir=$3 workdir=$4 node=$5 npm=$6
if [ ! -x "$node" ] || [ ! -x "$npm" ]; then
  echo "node or npm not found: skipping"
  exit 77
fi
mkdir -p "$npmdir" "$workdir"
need=""
for p in @mcap/core @mcap/support @foxglove/omgidl-parser @foxglove/omgidl-serialization; do
  [ -d "$npmdir/node_modules/$p" ] || need="$need $p"
done
if [ -n "$need" ]; then
  # shellcheck disable=SC2086
  if ! timeout 240 "$npm" install --prefix "$npmdir" --no-audit --no-fund --loglevel=error \
      --fetch-retries=1 --fetch-timeout=30000 $need; then
    echo "npm install of$need failed (registry unreachable?): skipping"
    exit 77
  fi
fi

# A private domain (ports 7400 + 250 * id, ids 1..230), from this shell's pid as transport::test_domain_id does.
domain=${NTVARM_DOMAIN_ID:-$(( $$ % 230 + 1 ))}
rm -rf "$workdir/csv" "$workdir"/bus.mcap "$workdir"/*.log
wait_log() {  # file text seconds
  i=0
  while ! grep -q "$2" "$1" 2>/dev/null; do
    i=$((i + 1))
    [ $i -gt $(( $3 * 20 )) ] && return 1
    sleep 0.05
  done
}
"$bindir/recorder" record --domain "$domain" -o "$workdir/bus.mcap" >"$workdir/record.out" 2>"$workdir/record.log" &
rec=$!
wait_log "$workdir/record.log" "recording domain" 20 || { echo "recorder did not start"; kill $rec; exit 1; }
"$bindir/ntvarm_pd_peer" --domain "$domain" --setpoint 0.7,0.4 --idle-exit 2 >"$workdir/peer.out" &
peer=$!
wait_log "$workdir/record.log" "writer on 'ntvarm/joint_command'" 20 || { echo "no controller seen"; kill $rec $peer; exit 1; }
sleep 0.3
"$bindir/plant_node" --domain "$domain" --duration 0.3 --q0 0.2,-0.3 --log-level warn >"$workdir/plant.out" || {
  echo "plant_node failed"; kill $rec $peer; exit 1; }
sleep 0.3
kill -INT $rec
wait $rec || { echo "recorder failed:"; cat "$workdir/record.log"; exit 1; }
wait $peer
"$bindir/recorder" export "$workdir/bus.mcap" --csv "$workdir/csv" || { echo "export failed"; exit 1; }
exec "$node" "$script" "$npmdir" "$workdir/bus.mcap" "$workdir/csv"
