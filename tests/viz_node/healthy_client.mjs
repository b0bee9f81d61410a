// The well-behaved FoxgloveClient of check_hostile_clients.mjs, in a process of its own: it subscribes to the
// arm's frames ("tf", at most tf_rate messages a second, whatever the run's rate) and prints how many it has
// received, every 50 ms, until its stdin closes. Apart from the attacker, so that the attack's own work
// (connects, malformed frames) does not stall its reads.
// usage: node healthy_client.mjs <node_modules parent dir> <ws url>
import { createRequire } from "node:module";
import path from "node:path";

const [jsDir, url] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(jsDir), "package.json"));
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
let states = 0;
client.on("advertise", (chs) => { for (const c of chs) if (c.topic === "tf") client.subscribe(c.id); });
client.on("message", () => { states++; });
const report = setInterval(() => process.stdout.write(`${states}\n`), 50);
process.stdin.resume();
process.stdin.on("end", () => { clearInterval(report); process.stdout.write(`${states}\n`); client.close(); process.exit(0); });
