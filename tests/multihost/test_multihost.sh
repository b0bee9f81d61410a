#!/usr/bin/env bash
# The loop across two "hosts": network namespaces A (plant) and B (controller) joined by a veth pair, Cyclone
# bound to the veth addresses with unicast discovery (no loopback).
#   test_multihost.sh BIN_DIR            the loop closes over the veth
#   test_multihost.sh BIN_DIR --netem    and a 5 ms tc netem delay on A's egress shows in the plant's
#                                        state-to-command latency; skipped (77) where the kernel has no sch_netem
set -u
bin="$1"
want_netem=0
[ "${2:-}" = "--netem" ] && want_netem=1
id=$$
A="ntvA$id" B="ntvB$id" va="nva$((id % 100000))" vb="nvb$((id % 100000))"
if ! ip netns add "$A" 2>/dev/null; then
  echo "SKIP: cannot create network namespaces here (needs root with CAP_SYS_ADMIN and CAP_NET_ADMIN)"
  exit 77
fi
dir="$(mktemp -d)"
cleanup() { ip netns del "$A" 2>/dev/null; ip netns del "$B" 2>/dev/null; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$dir"/*.out; do echo "--- $f"; tail -5 "$f"; done; exit 1; }
ip netns add "$B" || fail "cannot create namespace $B"
net="10.$(( (id / 250) % 200 + 20 )).$(( id % 250 ))"
ip link add "$va" type veth peer name "$vb" || fail "cannot create the veth pair"
ip link set "$va" netns "$A" && ip link set "$vb" netns "$B" || fail "cannot move the veth ends"
ip -n "$A" addr add "$net.1/24" dev "$va" && ip -n "$B" addr add "$net.2/24" dev "$vb" || fail "addresses"
for ns in "$A" "$B"; do ip -n "$ns" link set lo up; done
ip -n "$A" link set "$va" up && ip -n "$B" link set "$vb" up || fail "links up"

delay_ms=5
netem=0
if [ "$want_netem" = 1 ]; then
  if ip netns exec "$A" tc qdisc add dev "$va" root netem delay "${delay_ms}ms" 2>/dev/null; then
    netem=1
    echo "netem: ${delay_ms} ms delay on the plant's egress"
  else
    echo "SKIP: tc netem is not available in this kernel (sch_netem missing): the delay cannot be put on the link"
    exit 77
  fi
fi

config() {  # $1 interface address, $2 peer address
  cat <<XML
<CycloneDDS><Domain Id="any"><General><Interfaces><NetworkInterface address="$1"/></Interfaces>
<AllowMulticast>false</AllowMulticast></General>
<Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address="$2"/></Peers></Discovery>
</Domain></CycloneDDS>
XML
}
config "$net.1" "$net.2" > "$dir/a.xml"
config "$net.2" "$net.1" > "$dir/b.xml"

steps=1000
ip netns exec "$B" env CYCLONEDDS_URI="file://$dir/b.xml" "$bin/controller_node" --no-loopback --domain 3 \
  --name controller --controller pd_gravity --trajectory cosine --frequency 1 --amplitude 0.5 --duration 2 \
  > "$dir/controller.out" 2>&1 &
ctrl=$!
ip netns exec "$A" env CYCLONEDDS_URI="file://$dir/a.xml" "$bin/plant_node" --no-loopback --domain 3 \
  --mode lockstep --dt 0.002 --duration 2 --source controller --summary "$dir/plant.json" --start-timeout 20 \
  --peers controller --state-readers controller --command-writers controller \
  > "$dir/plant.out" 2>&1 || fail "the plant failed"
wait "$ctrl" || fail "the controller failed"

summary="$(cat "$dir/plant.json")"
applied="$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["commands_applied"])' "$dir/plant.json")"
p50="$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["latency_p50_us"])' "$dir/plant.json")"
tx="$(ip netns exec "$A" cat "/sys/class/net/$va/statistics/tx_packets")"
echo "commands applied $applied of $steps; state-to-command latency p50 $p50 us; $tx packets sent on $va"
[ "$applied" = "$steps" ] || fail "the loop did not close: $applied of $steps commands applied ($summary)"
# Every step crosses the veth twice (state out, command back): at least one packet per step left A on it.
[ "$tx" -ge "$steps" ] || fail "only $tx packets on the veth: the traffic did not use the interface"
if [ "$netem" = 1 ]; then
  # The state leaves A through the delayed egress: the round trip takes at least the delay.
  /usr/bin/python3 -c "import sys; sys.exit(0 if $p50 >= $delay_ms * 1000 * 0.95 else 1)" ||
    fail "latency p50 $p50 us does not reflect the ${delay_ms} ms delay"
fi
echo "PASS"
