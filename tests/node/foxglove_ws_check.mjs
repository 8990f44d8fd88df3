// Third-party check of common/foxglove_ws with Foxglove's own client, FoxgloveClient of
// @foxglove/ws-protocol, over the `ws` package (Node 20 has no global WebSocket). Driven by
// common/foxglove_ws/test/client_check.cmake (CTest foxglove_ws_client), which pipes the stdout
// of foxglove_ws_serve_test into this script:
//
//   foxglove_ws_serve_test --messages N | node foxglove_ws_check.mjs N
//
// Reads "port P" from stdin, connects to ws://127.0.0.1:P, checks serverInfo and advertise
// (schemaEncoding, the base64 protobuf schema, the text omgidl schema), subscribes to /ece/proto,
// checks N messages (subscription id, exact payload, exact 64-bit timestamp), unsubscribes and
// checks that nothing more arrives before the end marker channel /ece/done is advertised.
// Exit 0 when all holds; otherwise exit 1 with "FAIL: ..." naming what differs.
import wsProtocol from "@foxglove/ws-protocol"; // CommonJS: no named exports for ESM
import WebSocket from "ws";
import { createInterface } from "node:readline";

const { FoxgloveClient } = wsProtocol;
const expectedMessages = Number(process.argv[2] ?? 50);

// Keep in step with common/foxglove_ws/test/serve_test.cpp.
const payload = (i) => {
  const p = new Uint8Array((i * 37) % 300);
  for (let k = 0; k < p.length; k++) p[k] = (i * 7 + k * 13) & 0xff;
  return p;
};
const timestamp = (i) => 1700000000123456789n + BigInt(i) * 1000003n;
const descriptorBytes = () => Uint8Array.from({ length: 256 }, (_, i) => 255 - i);
const idl = "module ece { struct Test { long x; }; };";

const fail = (why) => {
  console.error(`FAIL: ${why}`);
  process.exit(1);
};
const check = (ok, why) => {
  if (!ok) fail(why);
};
const equalBytes = (a, b) => a.length === b.length && a.every((v, i) => v === b[i]);
setTimeout(() => fail("timed out after 30 s"), 30000).unref();

const readPort = () =>
  new Promise((resolve) => {
    const lines = createInterface({ input: process.stdin });
    lines.on("line", (line) => {
      const m = /^port (\d+)$/.exec(line.trim());
      if (m) {
        resolve(Number(m[1])); // before close(): its "close" event resolves too
        lines.close();
      }
    });
    lines.on("close", () => resolve(undefined));
  });

const port = await readPort();
check(port !== undefined, "the server printed no 'port N' line (did it start? see its output above)");

const client = new FoxgloveClient({
  ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
});

let serverInfo;
let protoChannel;
let subscription;
let received = 0;
let unsubscribed = false;
let finished = false;

client.on("error", (e) => fail(`client error: ${e?.message ?? e}`));
client.on("close", (e) => {
  if (finished) process.exit(0);
  fail(`connection closed early (code ${e?.code}, reason '${e?.reason ?? ""}')`);
});
client.on("status", (s) => {
  console.log(`server status (level ${s.level}): ${s.message}`);
  check(s.level < 2, `the server reported an error: ${s.message}`);
});

client.on("serverInfo", (info) => {
  serverInfo = info;
  check(info.name === "ece foxglove_ws interop", `serverInfo.name is '${info.name}'`);
  check(Array.isArray(info.capabilities) && info.capabilities.length === 0,
        `serverInfo.capabilities is ${JSON.stringify(info.capabilities)}, expected []`);
  check(info.metadata?.check === "foxglove_ws", `serverInfo.metadata is ${JSON.stringify(info.metadata)}`);
  check(typeof info.sessionId === "string" && info.sessionId.length > 0, "serverInfo.sessionId is missing");
});

client.on("advertise", (channels) => {
  check(serverInfo !== undefined, "advertise came before serverInfo");
  if (channels.some((c) => c.topic === "/ece/done")) {
    check(received === expectedMessages, `end marker after ${received} of ${expectedMessages} messages`);
    console.log(`OK: serverInfo, advertise, ${received} messages with exact payloads and timestamps, unsubscribe`);
    finished = true;
    client.close(); // a clean WebSocket close; exit when it is done
    setTimeout(() => process.exit(0), 2000).unref();
    return;
  }
  check(protoChannel === undefined, `a second advertise of ${JSON.stringify(channels.map((c) => c.topic))}`);
  const proto = channels.find((c) => c.topic === "/ece/proto");
  const text = channels.find((c) => c.topic === "/ece/idl");
  check(proto && text, `advertise lacks /ece/proto or /ece/idl: ${JSON.stringify(channels.map((c) => c.topic))}`);
  check(proto.encoding === "protobuf", `/ece/proto encoding '${proto.encoding}'`);
  check(proto.schemaEncoding === "protobuf", `/ece/proto schemaEncoding '${proto.schemaEncoding}'`);
  check(proto.schemaName === "ece.Test", `/ece/proto schemaName '${proto.schemaName}'`);
  const decoded = new Uint8Array(Buffer.from(proto.schema, "base64"));
  check(Buffer.from(decoded).toString("base64") === proto.schema, "/ece/proto schema is not canonical base64");
  check(equalBytes(decoded, descriptorBytes()), "/ece/proto schema does not decode (base64) to the schema bytes");
  check(text.encoding === "cdr" && text.schemaEncoding === "omgidl",
        `/ece/idl encoding '${text.encoding}' schemaEncoding '${text.schemaEncoding}'`);
  check(text.schema === idl, `/ece/idl schema is '${text.schema}'`);
  check(text.id !== proto.id, "two channels with one id");
  protoChannel = proto;
  subscription = client.subscribe(proto.id);
});

client.on("message", ({ subscriptionId, timestamp: t, data }) => {
  check(!unsubscribed, `a message (timestamp ${t}) arrived after unsubscribe`);
  const i = received;
  check(subscriptionId === subscription, `message ${i}: subscription id ${subscriptionId}, expected ${subscription}`);
  check(t === timestamp(i), `message ${i}: timestamp ${t}, expected ${timestamp(i)}`);
  const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  check(equalBytes(bytes, payload(i)), `message ${i}: payload of ${bytes.length} bytes differs from the expected ${payload(i).length}`);
  received++;
  if (received === expectedMessages) {
    client.unsubscribe(subscription);
    unsubscribed = true;
  }
});
