// Decodes every message of a recording made from the DDS bus with the reference TypeScript implementation
// (@foxglove/omgidl-parser on the omgidl schema embedded in the file, @foxglove/omgidl-serialization's
// MessageReader on the cdr bytes) and checks each value against `recorder export`'s CSV of the same file.
// usage: node check_omgidl_js.mjs <npm prefix dir> <recording.mcap> <csv dir>
import { createRequire } from "node:module";
import fs from "node:fs";
import path from "node:path";

const [npmDir, file, csvDir] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(npmDir), "package.json"));
const { McapIndexedReader } = require("@mcap/core");
const { loadDecompressHandlers } = require("@mcap/support");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

const fail = (msg) => {
  console.error(`FAIL: ${msg}`);
  process.exit(1);
};

// RFC 4180 CSV (the export quotes cells with commas, quotes or line breaks).
function parseCsv(text) {
  const rows = [];
  let row = [], cell = "", quoted = false;
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') { cell += '"'; i++; }
      else if (c === '"') quoted = false;
      else cell += c;
    } else if (c === '"') quoted = true;
    else if (c === ",") { row.push(cell); cell = ""; }
    else if (c === "\n") { row.push(cell); rows.push(row); row = []; cell = ""; }
    else cell += c;
  }
  if (cell !== "" || row.length > 0) { row.push(cell); rows.push(row); }
  return rows;
}

// The CSV column `name` of a decoded message: a scalar field, or element k of sequence `base` for `base<k>`.
function valueOf(message, name) {
  if (name in message) return { found: true, value: message[name] };
  const m = /^(.*?)(\d+)$/.exec(name);
  if (m && m[1] in message) {
    const seq = message[m[1]];
    const k = Number(m[2]) - 1;
    return { found: true, value: k < seq.length ? seq[k] : undefined };
  }
  return { found: false };
}

function same(value, cell) {
  if (value === undefined) return cell === "";
  if (typeof value === "bigint") return value === BigInt(cell);
  if (typeof value === "boolean") return (value ? "1" : "0") === cell;
  if (typeof value === "number") return value === Number(cell);  // %.17g reads back to the same double
  return String(value) === cell;
}

const fd = await fs.promises.open(file, "r");
const readable = {
  size: async () => BigInt((await fd.stat()).size),
  read: async (offset, length) => {
    const buf = Buffer.alloc(Number(length));
    await fd.read(buf, 0, Number(length), Number(offset));
    return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
  },
};
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers: await loadDecompressHandlers() });

const decoders = new Map();
for (const [id, ch] of reader.channelsById) {
  const schema = reader.schemasById.get(ch.schemaId);
  if (!schema || schema.encoding !== "omgidl" || ch.messageEncoding !== "cdr") fail(`channel ${ch.topic}: not omgidl/cdr`);
  const text = new TextDecoder().decode(schema.data);
  decoders.set(id, new MessageReader(schema.name, parseIDL(text)));
}

const csvByChannel = new Map();
for (const [id, ch] of reader.channelsById) {
  const csvPath = path.join(csvDir, ch.topic.replace(/[/\\: ]/g, "_").replace(/^_+/, "") + ".csv");
  if (!fs.existsSync(csvPath)) fail(`no CSV for ${ch.topic}`);
  const rows = parseCsv(fs.readFileSync(csvPath, "utf8"));
  const header = rows[0];
  const seqCol = header.indexOf("sequence");
  const bySequence = new Map(rows.slice(1).map((r) => [r[seqCol], r]));
  csvByChannel.set(id, { header, bySequence, topic: ch.topic });
}

let decoded = 0, values = 0;
const perTopic = {}, stepsByTopic = {};
for await (const msg of reader.readMessages()) {
  const message = decoders.get(msg.channelId).readMessage(msg.data);
  const csv = csvByChannel.get(msg.channelId);
  const row = csv.bySequence.get(String(msg.sequence));
  if (!row) fail(`${csv.topic}: message ${msg.sequence} missing from the CSV`);
  if (row[0] !== String(msg.logTime) || row[1] !== String(msg.publishTime)) fail(`${csv.topic}: times differ`);
  for (let c = 3; c < csv.header.length; c++) {
    const { found, value } = valueOf(message, csv.header[c]);
    if (!found) fail(`${csv.topic}: decoded message has no field for column ${csv.header[c]}`);
    if (!same(value, row[c])) {
      fail(`${csv.topic} #${msg.sequence}: ${csv.header[c]} decoded ${value}, exported ${row[c]}`);
    }
    values++;
  }
  perTopic[csv.topic] = (perTopic[csv.topic] ?? 0) + 1;
  if ("step" in message) (stepsByTopic[csv.topic] ??= []).push(BigInt(message.step));
  decoded++;
}
for (const [id, csv] of csvByChannel) {
  if ((perTopic[csv.topic] ?? 0) !== csv.bySequence.size) fail(`${csv.topic}: ${perTopic[csv.topic]} decoded, ${csv.bySequence.size} exported`);
}
// The run is 300 steps of 1 ms (plant_node --duration 0.3): states 0..300, each answered by the peer. The plant
// takes step 0 only once the recorder's readers are matched (run_omgidl_check.sh), so the recording holds all
// of them, in step order, and every decoded step must be there exactly once.
const kSteps = 300;
for (const topic of ["ntvarm/joint_state", "ntvarm/joint_command"]) {
  const steps = stepsByTopic[topic] ?? [];
  if (steps.length !== kSteps + 1) fail(`${topic}: ${steps.length} decoded, the run has ${kSteps + 1}`);
  steps.forEach((step, i) => {
    if (step !== BigInt(i)) fail(`${topic}: message ${i} in log order is step ${step}, expected ${i}`);
  });
}
console.log(`OK: ${decoded} messages decoded with the embedded omgidl schemas, ${values} values equal the export`);
console.log(JSON.stringify(perTopic));
