#!/bin/sh
# CTest driver of the live-view checks that need real clients (node, the npm clients in tests/js, Chromium):
#   npm_client  a lockstep scenario with viz: the official FoxgloveClient (check_npm_client.mjs)
#   live_page   a realtime scenario with viz: the live page in Chromium (check_live_page.mjs)
#   hostile     a viz_node started on its own before a lockstep run, without --run-id: it must find the run
#               by its nodes and watch it (its log names the run id of the run's summary.json); attacked
#               (check_hostile_clients.mjs); the same scenario run again without any viewer must give the
#               same plant.csv, byte for byte
# node, the pinned npm clients (tests/js, installed by scripts/install-deps.sh) and Chromium are part of the
# suite: without them this fails and says why, it never skips.
# usage: run_viz_js.sh <mode> <bin dir> <node> <tests/js dir> <script dir> <work dir>
set -u
mode=$1 bindir=$2 node=$3 jsdir=$4 here=$5 work=$6
[ -x "$node" ] || { echo "FAIL: node not found ('$node'; scripts/install-deps.sh installs it)"; exit 1; }
for p in @foxglove/ws-protocol @foxglove/omgidl-parser @foxglove/omgidl-serialization ws playwright-core; do
  [ -d "$jsdir/node_modules/$p" ] || { echo "FAIL: $jsdir/node_modules/$p is missing (scripts/install-deps.sh runs npm ci there)"; exit 1; }
done
if [ "$mode" = live_page ] && [ ! -x /usr/bin/chromium ]; then
  echo "FAIL: /usr/bin/chromium not found (scripts/install-deps.sh installs Debian's chromium)"; exit 1
fi
rm -rf "$work"; mkdir -p "$work"
# Private domains (ports 7400 + 250 * id) held as transport::test_domain_id holds them: an flock on
# $TMPDIR/ntvarm-test-domains/<id>.lock for this shell's life (its children inherit it), searched from a
# pid-derived id, so parallel tests never share a domain.
lockdir=${TMPDIR:-/tmp}/ntvarm-test-domains
mkdir -p "$lockdir" && chmod 1777 "$lockdir" 2>/dev/null
hold_domain() {  # fd; sets $held
  start=$(( $$ % 230 )) i=0
  while [ $i -lt 230 ]; do
    held=$(( 1 + (start + i) % 230 ))
    eval "exec $1>\"$lockdir/$held.lock\""
    flock -n "$1" && return 0
    i=$((i + 1))
  done
  echo "every test domain is held"; exit 1
}
if [ -n "${NTVARM_DOMAIN_ID:-}" ]; then
  domain=$NTVARM_DOMAIN_ID other_domain=$(( (NTVARM_DOMAIN_ID + 37) % 231 ))
else
  hold_domain 8; domain=$held
  hold_domain 9; other_domain=$held
fi

# The port a viz_node bound, from its log line "viz_node: serving ws://HOST:PORT ...".
port_from() {  # log seconds
  i=0
  while :; do
    p=$(sed -n 's|.*serving ws://[^:]*:\([0-9]*\).*|\1|p' "$1" 2>/dev/null | head -1)
    [ -n "$p" ] && { echo "$p"; return 0; }
    i=$((i + 1)); [ $i -gt $(( $2 * 10 )) ] && return 1
    sleep 0.1
  done
}

scenario() {  # file mode dt duration viz? estimator? first-controller-name first-controller-type
  cat >"$1" <<YAML
name: viz_check
robot: thesis2link
dt: $3
duration: $4
mode: $2
seed: 3
controller:
  controllers:
    - {name: $7, type: ${8}}
    - {name: pd, type: pd_gravity, params: {kp: 400, kv: 40}}
  active: $7
  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}
YAML
  [ "$5" = viz ] && printf 'viz: {port: 0}\n' >>"$1"
  [ "$6" = estimator ] && printf 'estimator: {every: 10}\n' >>"$1"
  # Realtime beside Chromium on two loaded cores: the time-shared controller misses tens of ms now and then,
  # and a safe hold fails the run. The live page is what is checked here (the loop's realtime behaviour has
  # its own tests), so the hold waits half a second.
  [ "$2" = realtime ] && printf 'plant: {hold_after: 250}\n' >>"$1"
  return 0
}

launch() {  # scenario run-dir domain
  "$bindir/ntv" launch "$1" --run-dir "$2" --domain "$3" --no-plot --quiet >"$2.out" 2>&1
}

case $mode in
npm_client|live_page)
  if [ "$mode" = npm_client ]; then scenario "$work/s.yaml" lockstep 0.002 30 viz none adaptive performance_adaptive; else scenario "$work/s.yaml" realtime 0.002 90 viz estimator pd_soft pd_gravity; fi
  launch "$work/s.yaml" "$work/run" "$domain" &
  run=$!
  if [ "$mode" = npm_client ]; then
    port=$(port_from "$work/run/logs/viz.log" 60) || { echo "viz_node did not start"; cat "$work/run.out"; kill $run; exit 1; }
    "$node" "$here/check_npm_client.mjs" "$jsdir" "ws://127.0.0.1:$port/" "$work/run" pd
  else
    "$node" "$here/check_live_page.mjs" "$jsdir" "$work/run/logs/viz.log" "$work/run" pd "$work"
  fi
  rc=$?
  wait $run || { echo "the run failed:"; cat "$work/run.out"; exit 1; }
  [ $rc -eq 0 ] || { cat "$work/run/logs/viz.log" | tail -20; exit $rc; }
  python3 -c "import json,sys; s=json.load(open('$work/run/viz_summary.json')); print('viz summary:', json.dumps(s['bridge']))"
  ;;
hostile)
  # 180 s of simulated time: the attack, the slow client's filling and the healthy client's last window take
  # about 6 s of wall time, which the run must outlast; plant + controller + viewer run 10 000-20 000 lockstep
  # steps/s here, so the run lasts 9-18 s.
  scenario "$work/s.yaml" lockstep 0.001 180 none none adaptive performance_adaptive
  # A send queue of 256 KiB: the client that never reads fills it (after its kernel socket buffers) within
  # seconds. The healthy one (a node process of its own) reads the frames, which the server sends at most
  # tf_rate (50) times a second whatever the run's rate, so the queue is seconds of headroom for it.
  "$bindir/viz_node" --domain "$domain" --port 0 --client-queue-bytes 262144 --summary "$work/viz_summary.json" \
    >"$work/viz.log" 2>&1 &
  viz=$!
  port=$(port_from "$work/viz.log" 30) || { echo "viz_node did not start"; cat "$work/viz.log"; kill $viz; exit 1; }
  launch "$work/s.yaml" "$work/with_viewer" "$domain" &
  run=$!
  "$node" "$here/check_hostile_clients.mjs" "$jsdir" "ws://127.0.0.1:$port/" "$work/hostile.json" 2
  rc=$?
  wait $run || { echo "the run with the attacked viewer failed:"; cat "$work/with_viewer.out"; kill $viz; exit 1; }
  kill -INT $viz; wait $viz || { echo "viz_node did not end cleanly"; tail "$work/viz.log"; exit 1; }
  [ $rc -eq 0 ] || { tail -20 "$work/viz.log"; exit $rc; }
  run_id=$(python3 -c "import json; print(json.load(open('$work/with_viewer/summary.json'))['run_id'])")
  grep -q "watching run $run_id " "$work/viz.log" || { echo "FAIL: viz_node did not say it watched run $run_id:"; head "$work/viz.log"; exit 1; }
  python3 -c "import json,sys; s=json.load(open('$work/viz_summary.json')); sys.exit(0 if s['run_id'] == '$run_id' else 1)" ||
    { echo "FAIL: viz_summary.json run_id is not $run_id"; exit 1; }
  launch "$work/s.yaml" "$work/without_viewer" "$other_domain" || { echo "the run without viewer failed"; exit 1; }
  # Lockstep is a function of the inputs: a viewer, attacked or not, must not change a single value.
  cmp "$work/with_viewer/plant.csv" "$work/without_viewer/plant.csv" || { echo "FAIL: plant.csv differs with the viewer"; exit 1; }
  echo "OK: viz_node found run $run_id by its nodes; plant.csv ($(wc -l <"$work/with_viewer/plant.csv") lines) identical with the attacked viewer and without; viz_node ended cleanly"
  tail -1 "$work/viz.log"
  ;;
*) echo "unknown mode $mode"; exit 2 ;;
esac
