// Third-party check of common/mcap with the reference TypeScript implementation (@mcap/core).
// Driven by common/mcap/test/mcap_interop.cpp (CTest mcap_third_party_reader):
//
//   node mcap_check.mjs read FILE EXPECTED.json   McapIndexedReader reads FILE; everything in
//                                                 EXPECTED.json must match (exit 1 otherwise)
//   node mcap_check.mjs expect-crc-error FILE     reading FILE's messages must fail with a CRC error
//   node mcap_check.mjs write FILE WRITTEN.json   McapWriter writes FILE (chunked, zstd, two
//                                                 channels, metadata, an attachment); WRITTEN.json
//                                                 says what it holds
//
// JSON conventions: 64-bit integers are decimal strings, bytes are hex strings.
import { McapIndexedReader, McapWriter } from "@mcap/core";
import zstd from "@foxglove/wasm-zstd";
import lz4 from "@foxglove/wasm-lz4";
import { open, readFile, writeFile } from "node:fs/promises";

const hex = (bytes) => Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength).toString("hex");
const unhex = (s) => new Uint8Array(Buffer.from(s, "hex"));
const mapToObject = (m) => Object.fromEntries([...m.entries()].sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0)));

class FileReadable {
  constructor(handle, size) {
    this.handle = handle;
    this.fileSize = size;
  }
  async size() {
    return BigInt(this.fileSize);
  }
  async read(offset, length) {
    const buf = new Uint8Array(Number(length));
    const { bytesRead } = await this.handle.read(buf, 0, buf.byteLength, Number(offset));
    if (bytesRead !== buf.byteLength) throw new Error(`short read at ${offset}`);
    return buf;
  }
}

class FileWritable {
  constructor(handle) {
    this.handle = handle;
    this.offset = 0n;
  }
  async write(buffer) {
    await this.handle.write(buffer);
    this.offset += BigInt(buffer.byteLength);
  }
  position() {
    return this.offset;
  }
}

const decompressHandlers = {
  zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
  lz4: (buffer, size) => lz4(buffer, Number(size)),
};

async function openIndexed(path) {
  await zstd.isLoaded;
  await lz4.isLoaded;
  const handle = await open(path, "r");
  const { size } = await handle.stat();
  const reader = await McapIndexedReader.Initialize({ readable: new FileReadable(handle, size), decompressHandlers });
  return { reader, handle };
}

// JSON with object keys sorted, so that key order never makes a difference.
const canonical = (v) =>
  JSON.stringify(v, (_, x) =>
    x && typeof x === "object" && !Array.isArray(x) ? Object.fromEntries(Object.entries(x).sort()) : x,
  );

const problems = [];
function expectEqual(what, got, want) {
  const g = canonical(got);
  const w = canonical(want);
  if (g !== w) problems.push(`${what}: got ${g.slice(0, 300)}, want ${w.slice(0, 300)}`);
}

async function read(path, expectedPath) {
  const want = JSON.parse(await readFile(expectedPath, "utf8"));
  const { reader, handle } = await openIndexed(path);
  try {
    expectEqual("header", { profile: reader.header.profile, library: reader.header.library }, want.header);
    const schemas = [...reader.schemasById.values()]
      .sort((a, b) => a.id - b.id)
      .map((s) => ({ id: s.id, name: s.name, encoding: s.encoding, data: hex(s.data) }));
    expectEqual("schemas", schemas, want.schemas);
    const channels = [...reader.channelsById.values()]
      .sort((a, b) => a.id - b.id)
      .map((c) => ({
        id: c.id,
        schema_id: c.schemaId,
        topic: c.topic,
        message_encoding: c.messageEncoding,
        metadata: mapToObject(c.metadata),
      }));
    expectEqual("channels", channels, want.channels);
    const st = reader.statistics;
    if (!st) {
      problems.push("no Statistics record");
    } else {
      expectEqual(
        "statistics",
        {
          message_count: st.messageCount.toString(),
          schema_count: st.schemaCount,
          channel_count: st.channelCount,
          attachment_count: st.attachmentCount,
          metadata_count: st.metadataCount,
          chunk_count: st.chunkCount,
          message_start_time: st.messageStartTime.toString(),
          message_end_time: st.messageEndTime.toString(),
          channel_message_counts: Object.fromEntries(
            [...st.channelMessageCounts.entries()].sort(([a], [b]) => a - b).map(([k, v]) => [String(k), v.toString()]),
          ),
        },
        want.statistics,
      );
      expectEqual("chunk_count vs chunk indexes", reader.chunkIndexes.length, st.chunkCount);
    }
    const metadata = [];
    for await (const m of reader.readMetadata()) metadata.push({ name: m.name, metadata: mapToObject(m.metadata) });
    expectEqual("metadata", metadata, want.metadata);
    const attachments = [];
    for await (const a of reader.readAttachments()) {
      attachments.push({
        name: a.name,
        media_type: a.mediaType,
        log_time: a.logTime.toString(),
        create_time: a.createTime.toString(),
        data: hex(a.data),
      });
    }
    expectEqual("attachments", attachments, want.attachments);

    // The indexed reader yields in log-time order; the expected list is sorted the same way
    // (log time, then channel, then sequence) so that ties compare equal.
    const key = (m) => [BigInt(m.log_time), m.channel_id, m.sequence];
    const cmp = (a, b) => {
      const ka = key(a), kb = key(b);
      for (let i = 0; i < 3; ++i) if (ka[i] !== kb[i]) return ka[i] < kb[i] ? -1 : 1;
      return 0;
    };
    const messages = [];
    const perTopic = {};
    for await (const m of reader.readMessages()) {
      const topic = reader.channelsById.get(m.channelId).topic;
      perTopic[topic] = (perTopic[topic] ?? 0) + 1;
      messages.push({
        topic,
        channel_id: m.channelId,
        sequence: m.sequence,
        log_time: m.logTime.toString(),
        publish_time: m.publishTime.toString(),
        data: hex(m.data),
      });
    }
    messages.sort(cmp);
    const wantMessages = [...want.messages].sort(cmp);
    expectEqual("message count", messages.length, wantMessages.length);
    expectEqual("messages per topic", mapToObject(new Map(Object.entries(perTopic))), want.per_topic);
    for (let i = 0; i < Math.min(messages.length, wantMessages.length); ++i) {
      expectEqual(`message ${i}`, messages[i], wantMessages[i]);
      if (problems.length > 20) break;
    }
    // A topic filter through the index.
    if (want.channels.length > 0) {
      const topic = want.channels[0].topic;
      let n = 0;
      for await (const m of reader.readMessages({ topics: [topic] })) {
        if (reader.channelsById.get(m.channelId).topic !== topic) problems.push(`topic filter yielded ${m.channelId}`);
        ++n;
      }
      expectEqual(`messages on ${topic} through the index`, n, want.per_topic[topic] ?? 0);
    }
  } finally {
    await handle.close();
  }
  if (problems.length) {
    console.error(`${path}: @mcap/core disagrees with what was written:\n  ${problems.join("\n  ")}`);
    process.exit(1);
  }
  console.log(`${path}: @mcap/core read it as written (${want.messages.length} messages)`);
}

async function expectCrcError(path) {
  const { reader, handle } = await openIndexed(path);
  try {
    let n = 0;
    for await (const _ of reader.readMessages()) ++n;
    console.error(`${path}: @mcap/core read ${n} messages without an error, expected a chunk CRC error`);
    process.exit(1);
  } catch (e) {
    if (!/CRC/i.test(String(e.message))) {
      console.error(`${path}: expected a CRC error, got: ${e.message}`);
      process.exit(1);
    }
    console.log(`${path}: @mcap/core rejected it: ${e.message}`);
  } finally {
    await handle.close();
  }
}

async function write(path, writtenPath) {
  await zstd.isLoaded;
  const handle = await open(path, "w");
  const writer = new McapWriter({
    writable: new FileWritable(handle),
    chunkSize: 2048,
    compressChunk: (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) }),
  });
  await writer.start({ profile: "ros2", library: "mcap_check.mjs" });
  const schemaData = new TextEncoder().encode("module ece { struct Pose { double x; double y; }; };");
  const schemaId = await writer.registerSchema({ name: "ece::Pose", encoding: "omgidl", data: schemaData });
  const channels = [
    { topic: "ece/pose", messageEncoding: "cdr", schemaId, metadata: new Map([["qos", "sensor"]]) },
    { topic: "ece/log", messageEncoding: "json", schemaId: 0, metadata: new Map() },
  ];
  const ids = [];
  for (const c of channels) ids.push(await writer.registerChannel(c));
  const messages = [];
  for (let i = 0; i < 300; ++i) {
    const c = i % 3 === 0 ? 1 : 0;
    const data = new Uint8Array(16 + (i % 50));
    for (let k = 0; k < data.length; ++k) data[k] = (i * 13 + k) & 0xff;
    const m = {
      channelId: ids[c],
      sequence: i,
      logTime: 2_000_000_000n + BigInt(i) * 1000n,
      publishTime: 2_000_000_000n + BigInt(i) * 1000n - 3n,
      data,
    };
    await writer.addMessage(m);
    messages.push({
      topic: channels[c].topic,
      channel_id: m.channelId,
      sequence: m.sequence,
      log_time: m.logTime.toString(),
      publish_time: m.publishTime.toString(),
      data: hex(data),
    });
    if (i === 150) {
      await writer.addMetadata({ name: "run", metadata: new Map([["robot", "gantry"], ["operator", "node"]]) });
    }
  }
  await writer.addAttachment({
    name: "notes.txt",
    mediaType: "text/plain",
    logTime: 7n,
    createTime: 6n,
    data: new TextEncoder().encode("written by @mcap/core"),
  });
  await writer.end();
  await handle.close();
  const written = {
    header: { profile: "ros2", library: "mcap_check.mjs" },
    schemas: [{ id: schemaId, name: "ece::Pose", encoding: "omgidl", data: hex(schemaData) }],
    channels: channels.map((c, i) => ({
      id: ids[i],
      schema_id: c.schemaId,
      topic: c.topic,
      message_encoding: c.messageEncoding,
      metadata: mapToObject(c.metadata),
    })),
    metadata: [{ name: "run", metadata: { operator: "node", robot: "gantry" } }],
    attachments: [{ name: "notes.txt", media_type: "text/plain", log_time: "7", create_time: "6", data: hex(new TextEncoder().encode("written by @mcap/core")) }],
    messages,
  };
  await writeFile(writtenPath, JSON.stringify(written, null, 1));
  console.log(`${path}: written by @mcap/core (${messages.length} messages)`);
}

const [mode, path, json] = process.argv.slice(2);
try {
  if (mode === "read" && path && json) await read(path, json);
  else if (mode === "expect-crc-error" && path) await expectCrcError(path);
  else if (mode === "write" && path && json) await write(path, json);
  else {
    console.error("usage: node mcap_check.mjs read FILE EXPECTED.json | expect-crc-error FILE | write FILE WRITTEN.json");
    process.exit(2);
  }
} catch (e) {
  console.error(`${path}: ${mode} failed: ${e.stack ?? e}`);
  process.exit(1);
}
