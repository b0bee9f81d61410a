// Writes MCAP files with the reference TypeScript writer (@mcap/core's McapWriter), so that our reader is
// checked on files it did not write: every chunk compression (zstd through @foxglove/wasm-zstd, lz4 frames
// through lz4js, none), chunked and not, with a full summary and with none. Next to each FILE.mcap goes
// FILE.json with what was written (schemas, channels, messages in write order, metadata, attachments) and
// whether the file has a summary.
// usage: node write_mcap_js.mjs <tests/js dir> <output dir>
import { createRequire } from "node:module";
import fs from "node:fs";
import path from "node:path";

const [jsDir, outDir] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(jsDir), "package.json"));
const { McapWriter } = require("@mcap/core");
const zstd = require("@foxglove/wasm-zstd");
const lz4 = require("lz4js");

class MemoryWritable {
  chunks = [];
  size = 0n;
  position() {
    return this.size;
  }
  async write(buffer) {
    this.chunks.push(Buffer.from(buffer));
    this.size += BigInt(buffer.byteLength);
  }
  bytes() {
    return Buffer.concat(this.chunks);
  }
}

// A deterministic byte stream (xorshift32), so every run writes the same files.
let state = 0x9e3779b9;
const nextByte = () => {
  state ^= state << 13;
  state >>>= 0;
  state ^= state >>> 17;
  state ^= state << 5;
  state >>>= 0;
  return state & 0xff;
};
const bytes = (n) => Uint8Array.from({ length: n }, nextByte);
const hex = (u8) => Buffer.from(u8.buffer, u8.byteOffset, u8.byteLength).toString("hex");

const compressors = {
  zstd: (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) }),
  lz4: (data) => ({ compression: "lz4", compressedData: Uint8Array.from(lz4.compress(data)) }),
  none: undefined,
};

const summaryOn = {
  useStatistics: true, useSummaryOffsets: true, repeatSchemas: true, repeatChannels: true,
  useAttachmentIndex: true, useMetadataIndex: true, useMessageIndex: true, useChunkIndex: true,
};
const summaryOff = {
  useStatistics: false, useSummaryOffsets: false, repeatSchemas: false, repeatChannels: false,
  useAttachmentIndex: false, useMetadataIndex: false, useMessageIndex: false, useChunkIndex: false,
};

const variants = [];
for (const compression of ["zstd", "lz4", "none"]) {
  for (const summary of [true, false]) variants.push({ chunked: true, compression, summary });
}
for (const summary of [true, false]) variants.push({ chunked: false, compression: "none", summary });

await zstd.isLoaded;
fs.mkdirSync(outDir, { recursive: true });
for (const v of variants) {
  const name = `js_${v.chunked ? "chunked" : "unchunked"}_${v.compression}_${v.summary ? "summary" : "nosummary"}`;
  const writable = new MemoryWritable();
  const writer = new McapWriter({
    writable,
    useChunks: v.chunked,
    chunkSize: 4096,  // small, so that each file has several chunks
    compressChunk: v.chunked ? compressors[v.compression] : undefined,
    ...(v.summary ? summaryOn : summaryOff),
  });
  const want = { summary: v.summary, chunked: v.chunked, compression: v.compression, schemas: [], channels: [],
                 messages: [], metadata: [], attachments: [] };
  await writer.start({ profile: "ntvarm-test", library: "@mcap/core" });
  const schemaDefs = [
    { name: "ntvarm::msg::JointState", encoding: "omgidl", data: new TextEncoder().encode("struct JointState { double q; };") },
    { name: "Other", encoding: "jsonschema", data: bytes(57) },
  ];
  const schemaIds = [];
  for (const s of schemaDefs) {
    const id = await writer.registerSchema(s);
    schemaIds.push(id);
    want.schemas.push({ id, name: s.name, encoding: s.encoding, data: hex(s.data) });
  }
  const channelDefs = [
    { topic: "ntvarm/joint_state", messageEncoding: "cdr", schemaId: schemaIds[0], metadata: new Map([["qos", "reliable"]]) },
    { topic: "other/topic", messageEncoding: "json", schemaId: schemaIds[1], metadata: new Map() },
    { topic: "schemaless", messageEncoding: "raw", schemaId: 0, metadata: new Map([["a", "1"], ["b", "2"]]) },
  ];
  const channelIds = [];
  for (const c of channelDefs) {
    const id = await writer.registerChannel(c);
    channelIds.push(id);
    want.channels.push({ id, topic: c.topic, message_encoding: c.messageEncoding, schema_id: c.schemaId,
                         metadata: Object.fromEntries(c.metadata) });
  }
  for (let i = 0; i < 300; i++) {
    const channelId = channelIds[i % channelIds.length];
    // Log times mostly increasing with a few steps back, as a writer fed by several threads produces them.
    const logTime = 1_000_000_000n + BigInt(i) * 1_000_000n - (i % 17 === 0 ? 3_500_000n : 0n);
    const data = bytes(1 + ((i * 37) % 300));
    const message = { channelId, sequence: i, logTime, publishTime: logTime - 1000n, data };
    await writer.addMessage(message);
    want.messages.push({ channel_id: channelId, sequence: i, log_time: logTime.toString(),
                         publish_time: message.publishTime.toString(), data: hex(data) });
    if (i === 150) {
      const md = { name: "run", metadata: new Map([["robot", "thesis2link"], ["dt", "0.002"]]) };
      await writer.addMetadata(md);
      want.metadata.push({ name: md.name, metadata: Object.fromEntries(md.metadata) });
      const at = { name: "scenario.yaml", logTime: 5n, createTime: 4n, mediaType: "text/yaml", data: bytes(200) };
      await writer.addAttachment(at);
      want.attachments.push({ name: at.name, log_time: "5", create_time: "4", media_type: at.mediaType,
                              data: hex(at.data) });
    }
  }
  await writer.end();
  fs.writeFileSync(path.join(outDir, `${name}.mcap`), writable.bytes());
  fs.writeFileSync(path.join(outDir, `${name}.json`), JSON.stringify(want));
}
console.log(`wrote ${variants.length} files into ${outDir}`);
