// bench_loop --full --viz --viz-attack: the viewer's clients while it is attacked for the whole run, the bad
// input of tests/viz_node/check_hostile_clients.mjs against a realtime loop. One FoxgloveClient subscribed to
// every channel, counting what arrives (the viewer someone watches); one client subscribed to every channel
// that never reads its socket; once the run is watched, 100 connects and disconnects (ten at a time, half without a
// close handshake), a 1 MiB message and an invalid WebSocket frame, each on a connection of its own; then
// every 500 ms malformed JSON, unknown ops and bad binary frames on one connection, and every 5 s another ten
// connects and disconnects. Prints a line once subscribed, its counts as JSON on SIGINT/SIGTERM.
// usage: node viz_attacker.mjs <tests/js dir (node_modules)> <ws url>
import { createRequire } from "node:module";
import path from "node:path";

const [jsDir, url] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(jsDir), "package.json"));
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const SUB = FoxgloveClient.SUPPORTED_SUBPROTOCOL;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const counts = { channels: 0, messages: 0, bytes: 0, slow_subscribed: 0, connects: 0, bad_messages: 0,
                 statuses: 0, oversized_close: null, invalid_frame_close: null, errors: 0 };

const open = () => new Promise((resolve, reject) => {
  const ws = new WebSocket(url, [SUB]);
  ws.once("open", () => { counts.connects++; resolve(ws); });
  ws.once("error", reject);
});
const closed = (ws) => new Promise((resolve) => ws.once("close", (code) => resolve(code)));

const good = new FoxgloveClient({ ws: new WebSocket(url, [SUB]) });
let announced = false;
good.on("advertise", (list) => {
  for (const c of list) good.subscribe(c.id);
  counts.channels += list.length;
  if (!announced) console.log(`viz_attacker: subscribed to ${counts.channels} channels`);
  announced = true;
});
good.on("message", ({ data }) => { counts.messages++; counts.bytes += data.byteLength; });

// The bus topics are advertised once viz_node watches the run (they come in one burst): the slow client
// subscribes to every channel until shortly after the joint state's, then stops reading; the attack starts
// then too.
let runWatched;
const watched = new Promise((resolve) => { runWatched = resolve; });
const slow = new WebSocket(url, [SUB]);
slow.on("message", (data, isBinary) => {
  if (isBinary) return;
  const m = JSON.parse(data.toString());
  if (m.op !== "advertise") return;
  slow.send(JSON.stringify({ op: "subscribe", subscriptions: m.channels.map((c) => ({ id: c.id, channelId: c.id })) }));
  counts.slow_subscribed += m.channels.length;
  if (m.channels.some((c) => c.topic === "ntvarm/joint_state")) {
    setTimeout(() => { slow._socket.pause(); runWatched(); }, 500);
  }
});

const finish = () => { console.log(JSON.stringify(counts)); process.exit(0); };
process.on("SIGINT", finish);
process.on("SIGTERM", finish);

const storm = async (n) => {
  for (let round = 0; round < n / 10; round++) {
    const batch = await Promise.all(Array.from({ length: 10 }, () => open()));
    batch.forEach((ws, i) => (i % 2 ? ws.terminate() : ws.close()));
    await sleep(20);
  }
};

try {
  await watched;
  await storm(100);
  const big = await open();
  const bigClosed = closed(big);
  big.send("x".repeat(1024 * 1024));
  counts.oversized_close = await bigClosed;
  const broken = await open();
  const brokenClosed = closed(broken);
  broken._socket.write(Buffer.from([0xff, 0x80, 1, 2, 3, 4]));
  counts.invalid_frame_close = await brokenClosed;

  const bad = await open();
  bad.on("message", (data, isBinary) => { if (!isBinary && JSON.parse(data.toString()).op === "status") counts.statuses++; });
  const text = ["not json", "[]", "{}", '{"op": 5}', '{"op":"subscribe"}', '{"op":"subscribe","subscriptions":[{"id":"x","channelId":1}]}',
                '{"op":"frobnicate"}', '{"op":"getParameters","parameterNames":[]}'];
  const binary = [Buffer.from([]), Buffer.from([0x02, 1, 2, 3, 4]), Buffer.from([0x01, 1])];
  for (let tick = 1; ; tick++) {
    await sleep(500);
    for (const t of text) bad.send(t);
    for (const b of binary) bad.send(b);
    counts.bad_messages += text.length + binary.length;
    if (tick % 10 === 0) await storm(10);
  }
} catch (e) {
  counts.errors++;
  console.log(`viz_attacker: ${e}`);
}
