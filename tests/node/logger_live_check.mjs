// The logger's live view seen by Foxglove's own client: FoxgloveClient of @foxglove/ws-protocol
// (over the `ws` package) connects to a running logger, subscribes to the ECE graph's scene
// (protobuf) and to the task status (cdr + omgidl), and decodes what arrives as Foxglove does:
// protobufjs from the advertised FileDescriptorSet (base64), @foxglove/omgidl-serialization
// from the advertised IDL text. Run by tests/e2e/order_test.cpp while an order runs:
//
//   node logger_live_check.mjs ws://127.0.0.1:PORT SECONDS
//
// Connects (retrying until the logger listens), and exits 0 with one JSON line once it decoded
// a foxglove.SceneUpdate with at least one box and a TaskStatus; otherwise exit 1 with
// "FAIL: ..." naming what is missing.
import wsProtocol from "@foxglove/ws-protocol"; // CommonJS: no named exports for ESM
import parser from "@foxglove/omgidl-parser";
import serialization from "@foxglove/omgidl-serialization";
import protobuf from "protobufjs";
import descriptor from "protobufjs/ext/descriptor/index.js";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const { parseIDL } = parser;
const { MessageReader } = serialization;
const url = process.argv[2];
const seconds = Number(process.argv[3] ?? 300);

const fail = (why) => {
  console.error(`FAIL: ${why}`);
  process.exit(1);
};
if (!url) fail("usage: logger_live_check.mjs ws://host:port seconds");

const seen = { scenes: 0, boxes: 0, statuses: 0, states: new Set(), channels: 0 };
setTimeout(
  () => fail(`after ${seconds} s: ${seen.channels} channels advertised, ${seen.scenes} scenes (at most ` +
             `${seen.boxes} boxes), ${seen.statuses} task statuses`),
  seconds * 1000,
).unref();

const decoders = new Map(); // subscription id -> { topic, decode }

function decoderFor(channel) {
  if (channel.encoding === "protobuf") {
    if (channel.schemaEncoding !== "protobuf") fail(`${channel.topic}: schemaEncoding '${channel.schemaEncoding}'`);
    const set = descriptor.FileDescriptorSet.decode(Buffer.from(channel.schema, "base64"));
    const type = protobuf.Root.fromDescriptor(set).lookupType(channel.schemaName);
    return (data) => type.toObject(type.decode(data), { defaults: true });
  }
  if (channel.encoding === "cdr") {
    if (channel.schemaEncoding !== "omgidl") fail(`${channel.topic}: schemaEncoding '${channel.schemaEncoding}'`);
    const reader = new MessageReader(channel.schemaName, parseIDL(channel.schema));
    return (data) => reader.readMessage(data);
  }
  fail(`${channel.topic}: encoding '${channel.encoding}'`);
}

function done() {
  return seen.boxes > 0 && seen.statuses > 0;
}

function connect(attempt) {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  let opened = false;
  ws.on("open", () => (opened = true));
  ws.on("error", () => {
    if (!opened) setTimeout(() => connect(attempt + 1), 500); // the logger is not listening yet
  });
  const client = new FoxgloveClient({ ws });
  client.on("error", () => {});
  client.on("status", (s) => {
    if (s.level >= 2) fail(`the logger reported an error: ${s.message}`);
  });
  client.on("advertise", (channels) => {
    for (const c of channels) {
      seen.channels += 1;
      if (c.topic !== "foxglove/ece_graph" && c.topic !== "ece/task/status") continue;
      const id = client.subscribe(c.id);
      decoders.set(id, { topic: c.topic, decode: decoderFor(c) });
    }
  });
  client.on("message", ({ subscriptionId, data }) => {
    const d = decoders.get(subscriptionId);
    if (!d) fail(`a message for unknown subscription ${subscriptionId}`);
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    let value;
    try {
      value = d.decode(bytes);
    } catch (e) {
      fail(`${d.topic}: does not decode: ${e.message}`);
    }
    if (d.topic === "foxglove/ece_graph") {
      seen.scenes += 1;
      const cubes = value.entities?.[0]?.cubes ?? [];
      seen.boxes = Math.max(seen.boxes, cubes.length);
      for (const cube of cubes) {
        if (!(cube.size.x > 0 && cube.size.y > 0 && cube.size.z > 0)) fail(`a box of size ${JSON.stringify(cube.size)}`);
      }
    } else {
      seen.statuses += 1;
      seen.states.add(String(value.state));
    }
    if (done()) {
      console.log(JSON.stringify({ ...seen, states: [...seen.states], attempts: attempt + 1 }));
      process.exit(0);
    }
  });
}

connect(0);
