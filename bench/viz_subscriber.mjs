// bench_loop --full --viz: the one client of the viewer, as Foxglove would be: the official FoxgloveClient
// subscribed to every channel viz_node advertises, counting what arrives. Prints a line once subscribed,
// and its counts as JSON on SIGINT/SIGTERM.
// usage: node viz_subscriber.mjs <tests/js dir (node_modules)> <ws url>
import { createRequire } from "node:module";
import path from "node:path";

const [jsDir, url] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(jsDir), "package.json"));
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
let messages = 0, bytes = 0, channels = 0;
client.on("advertise", (list) => {
  for (const c of list) client.subscribe(c.id);
  channels += list.length;
  console.log(`viz_subscriber: subscribed to ${channels} channels`);
});
client.on("message", ({ data }) => { messages++; bytes += data.byteLength; });
client.on("close", () => { console.log("viz_subscriber: connection closed"); });
const finish = () => { console.log(JSON.stringify({ channels, messages, bytes })); process.exit(0); };
process.on("SIGINT", finish);
process.on("SIGTERM", finish);
