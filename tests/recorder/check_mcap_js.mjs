// Independent check of ntvarm_mcap files with the reference TypeScript implementation (@mcap/core with the
// decompressors of @mcap/support): McapIndexedReader and McapStreamReader must both see exactly the schemas,
// channels, messages (bytes, sequence, log/publish times) and statistics recorded in the JSON sidecar.
// usage: node check_mcap_js.mjs <npm prefix dir> <dir with sample_*.mcap and their .json sidecars>
import { createRequire } from "node:module";
import fs from "node:fs";
import path from "node:path";

const [npmDir, sampleDir] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(npmDir), "package.json"));
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { loadDecompressHandlers } = require("@mcap/support");

const fail = (msg) => {
  console.error(`FAIL: ${msg}`);
  process.exit(1);
};
const hex = (u8) => Buffer.from(u8.buffer, u8.byteOffset, u8.byteLength).toString("hex");

function checkDefinitions(label, schemas, channels, want) {
  if (schemas.size !== want.schemas.length) fail(`${label}: ${schemas.size} schemas, want ${want.schemas.length}`);
  for (const s of want.schemas) {
    const got = schemas.get(s.id);
    if (!got || got.name !== s.name || got.encoding !== s.encoding || hex(got.data) !== s.data) {
      fail(`${label}: schema ${s.id} differs`);
    }
  }
  if (channels.size !== want.channels.length) fail(`${label}: ${channels.size} channels, want ${want.channels.length}`);
  for (const c of want.channels) {
    const got = channels.get(c.id);
    if (!got || got.topic !== c.topic || got.schemaId !== c.schema_id || got.messageEncoding !== c.message_encoding) {
      fail(`${label}: channel ${c.id} differs`);
    }
    const meta = Object.fromEntries(got.metadata);
    if (JSON.stringify(meta) !== JSON.stringify(c.metadata)) fail(`${label}: channel ${c.id} metadata differs`);
  }
}

function checkMessages(label, got, want) {
  if (got.length !== want.length) fail(`${label}: ${got.length} messages, want ${want.length}`);
  for (let i = 0; i < want.length; i++) {
    const g = got[i];
    const w = want[i];
    if (
      g.channelId !== w.channel_id ||
      g.sequence !== w.sequence ||
      g.logTime !== BigInt(w.log_time) ||
      g.publishTime !== BigInt(w.publish_time) ||
      hex(g.data) !== w.data
    ) {
      fail(`${label}: message ${i} differs (got seq ${g.sequence} t ${g.logTime}, want seq ${w.sequence} t ${w.log_time})`);
    }
  }
}

const decompressHandlers = await loadDecompressHandlers();
const samples = fs.readdirSync(sampleDir).filter((f) => f.endsWith(".mcap")).sort();
if (samples.length !== 3) fail(`expected 3 sample files in ${sampleDir}, found ${samples.length}`);

for (const name of samples) {
  const bytes = fs.readFileSync(path.join(sampleDir, name));
  const want = JSON.parse(fs.readFileSync(path.join(sampleDir, name + ".json"), "utf8"));

  // Indexed reader: summary, chunk indexes, message indexes; messages come in log-time order, ties in file order.
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  checkDefinitions(`${name} indexed`, indexed.schemasById, indexed.channelsById, want);
  const st = indexed.statistics;
  if (!st || st.messageCount !== BigInt(want.messages.length)) fail(`${name}: statistics message count`);
  if (st.chunkCount !== want.chunk_count || indexed.chunkIndexes.length !== want.chunk_count) {
    fail(`${name}: ${indexed.chunkIndexes.length} chunk indexes, want ${want.chunk_count}`);
  }
  for (const ci of indexed.chunkIndexes) {
    if (ci.compression !== want.compression) fail(`${name}: chunk compression '${ci.compression}'`);
  }
  const perChannel = new Map();
  for (const m of want.messages) perChannel.set(m.channel_id, (perChannel.get(m.channel_id) ?? 0n) + 1n);
  for (const [id, n] of perChannel) {
    if (st.channelMessageCounts.get(id) !== n) fail(`${name}: channel ${id} message count`);
  }
  if (indexed.metadataIndexes.length !== 1) fail(`${name}: metadata index count`);
  const byTime = want.messages
    .map((m, i) => [m, i])
    .sort((a, b) => {
      const d = BigInt(a[0].log_time) - BigInt(b[0].log_time);
      return d < 0n ? -1 : d > 0n ? 1 : a[1] - b[1];
    })
    .map(([m]) => m);
  const timeOrdered = [];
  for await (const m of indexed.readMessages({ validateCrcs: true })) timeOrdered.push(m);
  checkMessages(`${name} indexed`, timeOrdered, byTime);

  // Streaming reader over the whole file: every record in file order, CRCs validated.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  const schemas = new Map();
  const channels = new Map();
  const fileOrdered = [];
  let sawFooter = false;
  for (let rec; (rec = stream.nextRecord()); ) {
    if (rec.type === "Schema") schemas.set(rec.id, rec);
    if (rec.type === "Channel") channels.set(rec.id, rec);
    if (rec.type === "Message") fileOrdered.push(rec);
    if (rec.type === "Footer") sawFooter = true;
  }
  if (!stream.done() || !sawFooter) fail(`${name}: stream reader did not reach the footer`);
  checkDefinitions(`${name} stream`, schemas, channels, want);
  checkMessages(`${name} stream`, fileOrdered, want.messages);
  console.log(`${name}: ok (${want.messages.length} messages, ${want.chunk_count} ${want.compression || "uncompressed"} chunks)`);
}
console.log("all samples match");
