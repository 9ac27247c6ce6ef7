// Reads a rosbag2 bag with Foxglove's reader and prints a JSON summary on stdout:
//   node read_bag.js BAG_FOLDER IDL_FOLDER
// Standard ROS 2 types are decoded by the reader with Foxglove's own ROS 2 definitions;
// macsi_msgs types with definitions that Foxglove's ROS 2 IDL parser reads from our IDL files.
"use strict";
const fs = require("fs");
const path = require("path");
const { Rosbag2, SqliteSqljs } = require("@foxglove/rosbag2-web");
const { parseRos2idl } = require("@foxglove/ros2idl-parser");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");

function idlFiles(dir) {
  const out = [];
  for (const e of fs.readdirSync(dir, { withFileTypes: true })) {
    const p = path.join(dir, e.name);
    if (e.isDirectory()) out.push(...idlFiles(p));
    else if (e.name.endsWith(".idl")) out.push(p);
  }
  return out.sort();
}

// one IDL document with every definition (the parser resolves names, not #include lines)
function parseIdl(dir) {
  const text = idlFiles(dir)
    .map((f) => fs.readFileSync(f, "utf8").replace(/^#include.*$/gm, ""))
    .join("\n");
  return parseRos2idl(text);
}

// JSON-friendly values: byte arrays as {bytes, sum}, typed arrays as arrays, bigints as numbers
function plain(value) {
  if (value instanceof Uint8Array) {
    let sum = 0;
    for (const b of value) sum = (sum + b) % 1000000007;
    return { bytes: value.length, sum };
  }
  if (typeof value === "bigint") return Number(value);
  if (ArrayBuffer.isView(value)) return Array.from(value, (v) => (typeof v === "bigint" ? Number(v) : v));
  if (Array.isArray(value)) return value.map(plain);
  if (value && typeof value === "object") {
    const o = {};
    for (const [k, v] of Object.entries(value)) o[k] = plain(v);
    return o;
  }
  return value;
}

async function main() {
  const [bagDir, idlDir] = process.argv.slice(2);
  const metadata = fs.readFileSync(path.join(bagDir, "metadata.yaml"), "utf8");
  const dbFile = fs.readdirSync(bagDir).find((f) => f.endsWith(".db3"));
  // the WebAssembly SQLite handed over as bytes (no fetch in Node)
  await SqliteSqljs.Initialize({ wasmBinary: fs.readFileSync(require.resolve("@foxglove/sql.js/dist/sql-wasm.wasm")) });
  const bag = new Rosbag2([new SqliteSqljs(new Uint8Array(fs.readFileSync(path.join(bagDir, dbFile))))]);
  await bag.open();
  const defs = parseIdl(idlDir);
  const topics = await bag.readTopics();
  const counts = await bag.messageCounts();
  const out = { topics: {}, messages: {} };
  const ours = [], standard = [];
  for (const t of topics) {
    out.topics[t.name] = {
      type: t.type,
      serialization_format: t.serializationFormat,
      count: counts.get(t.name) ?? 0,
      in_metadata: metadata.includes(t.name),
      reliability: t.offeredQosProfiles.map((q) => q.reliability),
    };
    out.messages[t.name] = [];
    (t.type.startsWith("macsi_msgs/") ? ours : standard).push(t);
  }
  // standard types: the reader's full decoding path
  for await (const m of bag.readMessages({ topics: standard.map((t) => t.name) })) {
    out.messages[m.topic.name].push(plain(m.value));
  }
  // our types: raw CDR decoded with the IDL definitions, the message's own type first
  const readers = new Map();
  for (const t of ours) {
    const root = defs.find((d) => d.name === t.type);
    if (!root) throw new Error("no IDL definition for " + t.type);
    readers.set(t.name, new MessageReader([root, ...defs.filter((d) => d !== root)]));
  }
  for await (const m of bag.readMessages({ topics: ours.map((t) => t.name), rawMessages: true })) {
    out.messages[m.topic.name].push(plain(readers.get(m.topic.name).readMessage(m.data)));
  }
  const [start, end] = await bag.timeRange();
  out.time_range_ns = [Number(start.sec) * 1e9 + start.nsec, Number(end.sec) * 1e9 + end.nsec];
  await bag.close();
  console.log(JSON.stringify(out));
}

main().catch((e) => {
  console.error("read_bag: " + (e && e.stack ? e.stack : e));
  process.exit(1);
});
