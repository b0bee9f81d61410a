// Bad input against a running viz_node: a client that subscribes to everything and never reads, malformed
// JSON, unknown ops, invalid WebSocket frames, an oversized message, and 100 connects/disconnects, while a
// well-behaved FoxgloveClient (another process) keeps receiving the arm's frames. The server must answer
// each bad message (status) or close only that connection, count what it dropped for the slow client, and
// keep serving.
// Writes what it saw to <out.json> for the driver (which also checks the loop).
// usage: node check_hostile_clients.mjs <node_modules parent dir> <ws url> <out.json> <seconds>
import { createRequire } from "node:module";
import { spawn } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

const [jsDir, url, outFile, seconds] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(jsDir), "package.json"));
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const fail = (m) => { console.error("FAIL: " + m); process.exit(1); };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
setTimeout(() => fail("timed out"), 300000).unref();
const SUB = FoxgloveClient.SUPPORTED_SUBPROTOCOL;
const httpBase = url.replace("ws://", "http://").replace(/\/$/, "");
const stats = async () => (await fetch(httpBase + "/stats")).json();

const open = (maxPayload) => new Promise((resolve, reject) => {
  const ws = new WebSocket(url, [SUB], { maxPayload: maxPayload ?? 100 * 1024 * 1024 });
  ws.once("open", () => resolve(ws));
  ws.once("error", reject);
});
const closed = (ws) => new Promise((resolve) => ws.once("close", (code) => resolve(code)));

// The healthy client, in a process of its own (healthy_client.mjs): it reports its count of frame messages.
const good = spawn(process.execPath, [path.join(path.dirname(fileURLToPath(import.meta.url)), "healthy_client.mjs"),
                                      jsDir, url], { stdio: ["pipe", "pipe", "inherit"] });
let goodStates = 0;
let goodOut = "";
good.stdout.on("data", (d) => {
  goodOut += d;
  const lines = goodOut.split("\n");
  goodOut = lines.pop();
  if (lines.length) goodStates = Number(lines[lines.length - 1]);
});
good.on("exit", (code) => { if (code !== 0 && code !== null) fail(`the healthy client exited with ${code}`); });

// The client that never reads: subscribes to every channel it is told of, then stops reading its socket
// once it has the joint state's (channels are advertised as the viewer discovers the run's topics: a pause
// after the first advertisement could leave it without the one that fills its queue).
const slow = await open();
let slowPaused = false;
slow.on("message", (data, isBinary) => {
  if (isBinary || slowPaused) return;
  const m = JSON.parse(data.toString());
  if (m.op !== "advertise") return;
  slow.send(JSON.stringify({ op: "subscribe", subscriptions: m.channels.map((c) => ({ id: c.id, channelId: c.id })) }));
  if (m.channels.some((c) => c.topic === "ntvarm/joint_state")) {
    slowPaused = true;
    setTimeout(() => slow._socket.pause(), 50);
  }
});

// The attack starts once the run is under way.
while (goodStates < 20) await sleep(50);

// Malformed and unknown messages on one connection: each is answered with a status, the connection stays.
const bad = await open();
const statuses = [];
bad.on("message", (data, isBinary) => { if (!isBinary) { const m = JSON.parse(data.toString()); if (m.op === "status") statuses.push(m); } });
const malformedText = ["not json", "[]", "{}", '{"op": 5}', '{"op":"subscribe"}', '{"op":"subscribe","subscriptions":[{"id":"x","channelId":1}]}',
                       '{"op":"unsubscribe","subscriptionIds":"all"}', '{"op":"advertise","channels":[{"id":1}]}', "\u0000\u0001"];
const unknownOps = ['{"op":"frobnicate"}', '{"op":"getParameters","parameterNames":[]}', '{"op":"fetchAsset","uri":"x","requestId":1}'];
const malformedBinary = [Buffer.from([]), Buffer.from([0x02, 1, 2, 3, 4]), Buffer.from([0x01, 1]), Buffer.from([0xff])];
for (const t of malformedText) bad.send(t);
for (const t of unknownOps) bad.send(t);
for (const b of malformedBinary) bad.send(b);
bad.send(JSON.stringify({ op: "advertise", channels: [{ id: 1, topic: "ntvarm/joint_command", encoding: "cdr", schemaName: "x" }] }));
// Each bad message is answered; on a loaded machine the answers may take a while.
const expectStatuses = malformedText.length + unknownOps.length + malformedBinary.length + 1;
for (const until = Date.now() + 15000; statuses.length < expectStatuses && Date.now() < until;) await sleep(100);
await sleep(500);  // and no more than that
if (statuses.length !== expectStatuses) fail(`${statuses.length} status answers to ${expectStatuses} bad messages`);
if (bad.readyState !== WebSocket.OPEN) fail("the server closed the connection that sent bad JSON");

// An oversized message closes that connection only: with 1009 (message too big) when the close frame gets
// through, 1006 when the server drops the connection while the client is still sending the frame.
const big = await open();
const bigClosed = closed(big);
big.send("x".repeat(1024 * 1024));
const bigCode = await bigClosed;
if (bigCode !== 1009 && bigCode !== 1006) fail(`oversized message: close code ${bigCode}`);

// An invalid WebSocket frame (reserved bits and an undefined opcode) fails that connection only.
const broken = await open();
const brokenClosed = closed(broken);
broken._socket.write(Buffer.from([0xff, 0x80, 1, 2, 3, 4]));
const brokenCode = await brokenClosed;

// 100 connects and disconnects, ten at a time, half of them dropped without a close handshake.
for (let round = 0; round < 10; round++) {
  const batch = await Promise.all(Array.from({ length: 10 }, () => open()));
  batch.forEach((ws, i) => (i % 2 ? ws.terminate() : ws.close()));
  await sleep(20);
}

// The slow client's queue fills once the kernel's socket buffers are full; then the healthy client must
// still receive.
const fillDeadline = Date.now() + 90000;
while ((await stats()).bridge.dropped_slow_client === 0 && Date.now() < fillDeadline) await sleep(500);
const statesBefore = goodStates;
await sleep(Number(seconds) * 1000);
// After all that, a new client is served as the first one was.
const late = new FoxgloveClient({ ws: new WebSocket(url, [SUB]) });
const lateInfo = await new Promise((resolve) => { late.on("serverInfo", resolve); setTimeout(() => resolve(null), 10000); });
late.close();
const s = await stats();
const result = { goodStates, goodStatesLastWindow: goodStates - statesBefore, bigCode, brokenCode, stats: s,
                 badStillOpen: bad.readyState === WebSocket.OPEN, statuses: statuses.length, lateServed: lateInfo !== null,
                 malformedSent: malformedText.length + malformedBinary.length, unknownOpsSent: unknownOps.length };
fs.writeFileSync(outFile, JSON.stringify(result, null, 1));
console.log(JSON.stringify(result));
if (result.goodStatesLastWindow === 0) fail("the healthy client stopped receiving");
if (s.bridge.malformed < result.malformedSent) fail(`malformed counted ${s.bridge.malformed} < ${result.malformedSent}`);
if (s.bridge.unknown_ops !== unknownOps.length) fail(`unknown ops counted ${s.bridge.unknown_ops}`);
if (s.bridge.refused_publishes < 1) fail("the advertisement on ntvarm/joint_command was not refused");
if (s.bridge.connections < 104) fail(`${s.bridge.connections} connections counted`);
if (s.bridge.dropped_slow_client === 0) fail("nothing was dropped for the client that never reads");
// Only the slow client and the healthy one subscribe; the slow one must drop (it never reads) before it can be
// closed (control messages get four times the room), so one client with drops is the slow one, alone.
if (s.bridge.clients_with_drops !== 1 || s.bridge.max_drops_one_client !== s.bridge.dropped_slow_client)
  fail(`drops for ${s.bridge.clients_with_drops} clients (the slow one alone expected)`);
if (s.bridge.disconnections < 102) fail(`${s.bridge.disconnections} disconnections counted`);
if (s.bridge.clients > 4) fail(`${s.bridge.clients} sessions left: closed connections were not forgotten`);
if (!result.lateServed) fail("a client connecting after the attack got no serverInfo");
console.log("OK: bad input answered and counted, slow client dropped alone, healthy client served");
process.exit(0);
