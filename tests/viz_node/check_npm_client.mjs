// The official Foxglove client against viz_node during a lockstep run: @foxglove/ws-protocol's
// FoxgloveClient (over the `ws` package, subprotocol foxglove.websocket.v1) subscribes to the joint state
// and the commands, @foxglove/omgidl-serialization decodes them with the schema the server advertised, and
// every decoded state must equal the plant's own log (plant.csv) of that step. Midway it publishes a
// ControllerSelect (encoded with the same library's MessageWriter) through clientPublish, and the run's
// controller summary must show the switch.
// usage: node check_npm_client.mjs <node_modules parent dir> <ws url> <run dir> <controller to switch to>
import { createRequire } from "node:module";
import fs from "node:fs";
import path from "node:path";

const [jsDir, url, runDir, target] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(jsDir), "package.json"));
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader, MessageWriter } = require("@foxglove/omgidl-serialization");
const WebSocket = require("ws");

const fail = (m) => { console.error("FAIL: " + m); process.exit(1); };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
setTimeout(() => fail("timed out"), 240000).unref();

const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
const readers = new Map();  // subscription id -> {topic, reader}
const states = new Map();   // step -> decoded JointState
const commandControllers = new Set();
let idl = null, serverInfo = null, switchSent = false, accepted = null, closed = false;
const requestId = 4242n;

client.on("serverInfo", (i) => { serverInfo = i; });
client.on("advertise", (channels) => {
  for (const c of channels) {
    if (c.topic !== "ntvarm/joint_state" && c.topic !== "ntvarm/joint_command") continue;
    if (c.encoding !== "cdr" || c.schemaEncoding !== "omgidl") fail(`${c.topic}: ${c.encoding}/${c.schemaEncoding}`);
    idl = parseIDL(c.schema);
    const id = client.subscribe(c.id);
    readers.set(id, { topic: c.topic, reader: new MessageReader(c.schemaName, idl) });
  }
});
client.on("status", (s) => {
  if (s.message.includes(`request ${requestId}`)) accepted = s.message.startsWith("accepted");
  if (s.level >= 1 && !s.message.includes(`request ${requestId}`)) console.log("status:", s.message);
});
client.on("close", () => { closed = true; });
client.on("error", (e) => console.error("client error:", String(e)));
client.on("message", ({ subscriptionId, data }) => {
  const sub = readers.get(subscriptionId);
  if (!sub) return;
  const m = sub.reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  if (sub.topic === "ntvarm/joint_state") states.set(BigInt(m.step), m);
  else commandControllers.add(m.controller);
  if (!switchSent && states.size >= 300) {
    switchSent = true;
    const channel = client.advertise({ topic: "ntvarm/controller_select", encoding: "cdr",
                                       schemaName: "ntvarm::msg::ControllerSelect" });
    const writer = new MessageWriter("ntvarm::msg::ControllerSelect", idl);
    client.sendMessage(channel, writer.writeMessage({ robot_id: 0, controller: target, at_step: 0n,
                                                      blend_steps: 0, request_id: requestId }));
  }
});

// The launcher writes summary.json after every node ended.
while (!fs.existsSync(path.join(runDir, "summary.json"))) await sleep(200);
if (!closed) client.close();
if (!serverInfo) fail("no serverInfo");
if (!switchSent) fail(`only ${states.size} states received: no switch sent`);
if (accepted !== true) fail(`the switch request was not reported accepted (${accepted})`);

const lines = fs.readFileSync(path.join(runDir, "plant.csv"), "utf8").trim().split("\n");
const header = lines[0].split(",");
const col = (name) => header.indexOf(name);
let compared = 0, values = 0, lastLogged = -1n;
for (const line of lines.slice(1)) {
  lastLogged = BigInt(line.slice(0, line.indexOf(",")));
  const cells = line.split(",");
  const m = states.get(BigInt(cells[col("step")]));
  if (!m) continue;
  for (const field of ["q", "qd", "q_true", "qd_true"]) {
    m[field].forEach((v, j) => {
      const logged = Number(cells[col(`${field}${j + 1}`)]);
      // plant.csv keeps 12 significant digits: it differs from the double by at most half a unit in the 12th.
      if (Math.abs(v - logged) > 5e-12 * Math.max(1, Math.abs(v))) fail(`step ${cells[0]} ${field}${j + 1}: ${v} vs ${logged}`);
      values++;
    });
  }
  compared++;
}
// The plant also publishes the state it ends in (step N); it logs each step with the torque it applied, so
// that one state has no row.
const unlogged = [...states.keys()].filter((k) => k > lastLogged);
if (compared < 300 || compared + unlogged.length !== states.size || unlogged.some((k) => k !== lastLogged + 1n))
  fail(`${states.size} states received, ${compared} found in plant.csv (last row step ${lastLogged})`);
const summary = JSON.parse(fs.readFileSync(path.join(runDir, "controller_summary.json"), "utf8"));
if (summary.active !== target || summary.switch_count < 1) fail(`controller summary: active ${summary.active}, ${summary.switch_count} switches`);
if (!commandControllers.has(target)) fail(`no command computed by '${target}' seen (${[...commandControllers]})`);
console.log(`OK: ${compared} states equal plant.csv (${values} values); switch to '${target}' accepted; ` +
            `controller summary active '${summary.active}' after ${summary.switch_count} switch(es); ` +
            `commands seen from ${[...commandControllers].join(", ")}`);
process.exit(0);
