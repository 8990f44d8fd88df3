// Third-party check of the logger's files (services/logger), driven by CTest
// logger_foxglove_reads_omgidl: what Foxglove does with an `omgidl` channel. For each channel,
// parseIDL(the schema's text) (@foxglove/omgidl-parser) and a MessageReader(schema.name,
// definitions) (@foxglove/omgidl-serialization); every message is decoded, and with
// EXPECTED.json ({topic: [value, ...]}, enumerators as numbers, 64-bit integers as strings)
// every value must be what our codec read.
//
//   node logger_omgidl_check.mjs FILE.mcap [EXPECTED.json]     exit 1 naming each problem
import { McapIndexedReader } from "@mcap/core";
import zstd from "@foxglove/wasm-zstd";
import lz4 from "@foxglove/wasm-lz4";
import parser from "@foxglove/omgidl-parser";
import serialization from "@foxglove/omgidl-serialization";
import { open, readFile } from "node:fs/promises";

const { parseIDL } = parser;
const { MessageReader } = serialization;

await zstd.isLoaded;
await lz4.isLoaded;
const [file, expectedFile] = process.argv.slice(2);
const handle = await open(file, "r");
const { size } = await handle.stat();
const readable = {
  size: async () => BigInt(size),
  read: async (offset, length) => {
    const buf = new Uint8Array(Number(length));
    const { bytesRead } = await handle.read(buf, 0, buf.byteLength, Number(offset));
    if (bytesRead !== buf.byteLength) throw new Error(`short read at ${offset}`);
    return buf;
  },
};
const reader = await McapIndexedReader.Initialize({
  readable,
  decompressHandlers: { zstd: (b, n) => zstd.decompress(b, Number(n)), lz4: (b, n) => lz4(b, Number(n)) },
});
const expected = expectedFile ? JSON.parse(await readFile(expectedFile, "utf8")) : null;

const problems = [];
const readers = new Map();
for (const [id, channel] of reader.channelsById) {
  const schema = reader.schemasById.get(channel.schemaId);
  if (!schema) continue;  // a type outside our IDL: no schema
  if (schema.encoding !== "omgidl" || channel.messageEncoding !== "cdr") {
    problems.push(`${channel.topic}: schema encoding ${schema.encoding}, message encoding ${channel.messageEncoding}`);
    continue;
  }
  try {
    readers.set(id, new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
  } catch (e) {
    problems.push(`${channel.topic}: schema ${schema.name} does not parse: ${e.message}`);
  }
}

// ours: from EXPECTED.json; theirs: what MessageReader returned.
function compare(ours, theirs, path) {
  if (ArrayBuffer.isView(theirs)) theirs = Array.from(theirs);
  if (typeof theirs === "bigint") theirs = theirs.toString();
  if (Array.isArray(ours)) {
    if (!Array.isArray(theirs)) return problems.push(`${path}: expected a list, got ${typeof theirs}`);
    if (ours.length !== theirs.length) return problems.push(`${path}: ${theirs.length} elements, expected ${ours.length}`);
    ours.forEach((v, i) => compare(v, theirs[i], `${path}[${i}]`));
  } else if (ours !== null && typeof ours === "object") {
    if (theirs === null || typeof theirs !== "object") return problems.push(`${path}: expected a struct`);
    const a = Object.keys(ours).sort().join(","), b = Object.keys(theirs).sort().join(",");
    if (a !== b) return problems.push(`${path}: members ${b}, expected ${a}`);
    for (const k of Object.keys(ours)) compare(ours[k], theirs[k], `${path}.${k}`);
  } else if (typeof theirs === "bigint" ? theirs.toString() !== ours : theirs !== ours) {
    problems.push(`${path}: ${String(theirs)}, expected ${ours}`);
  }
}

const counts = {};
for await (const m of reader.readMessages()) {
  const r = readers.get(m.channelId);
  if (!r) continue;
  const topic = reader.channelsById.get(m.channelId).topic;
  const i = counts[topic] ?? 0;
  counts[topic] = i + 1;
  let value;
  try {
    value = r.readMessage(m.data);
  } catch (e) {
    problems.push(`${topic}: message ${m.sequence} does not decode: ${e.message}`);
    continue;
  }
  if (expected) {
    if (!expected[topic] || i >= expected[topic].length) problems.push(`${topic}: message ${i} was not expected`);
    else compare(expected[topic][i], value, `${topic}[${i}]`);
  }
}
if (expected) {
  for (const [topic, values] of Object.entries(expected)) {
    if ((counts[topic] ?? 0) !== values.length) problems.push(`${topic}: ${counts[topic] ?? 0} messages, expected ${values.length}`);
  }
}
for (const p of problems.slice(0, 50)) console.error(p);
console.log(`${readers.size} omgidl schemas parsed, ${Object.values(counts).reduce((a, b) => a + b, 0)} messages decoded, ${problems.length} problems`);
process.exit(problems.length ? 1 : 0);
