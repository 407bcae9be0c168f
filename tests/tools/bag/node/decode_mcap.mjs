// Reads an MCAP file the way Foxglove does, with readers no one here wrote: @mcap/core's
// indexed reader, the ros2msg schema stored in the file parsed by @foxglove/rosmsg, every
// message decoded by @foxglove/rosmsg2-serialization. Writes one summary per message as JSON.
// usage: node decode_mcap.mjs FILE.mcap OUT.json [--schemas-only]
// --schemas-only: parse every schema of the summary and build its decoder; write their names.
import { open, writeFile } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const [file, outJson, mode] = process.argv.slice(2);
if (!file || !outJson) {
  console.error("usage: node decode_mcap.mjs FILE.mcap OUT.json");
  process.exit(2);
}
const handle = await open(file, "r");
const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle) });
if (reader.header.profile !== "ros2") throw new Error(`profile is '${reader.header.profile}', not ros2`);
if (mode === "--schemas-only") {
  const parsed = [];
  for (const schema of reader.schemasById.values()) {
    if (schema.encoding !== "ros2msg") throw new Error(`${schema.name}: encoding ${schema.encoding}`);
    new MessageReader(parse(new TextDecoder().decode(schema.data), { ros2: true }));
    parsed.push(schema.name);
  }
  await handle.close();
  await writeFile(outJson, JSON.stringify({ schemas: parsed }, null, 1));
  console.log(`parsed ${parsed.length} schemas`);
  process.exit(0);
}
const decoders = new Map();
const out = [];
for await (const msg of reader.readMessages()) {
  const channel = reader.channelsById.get(msg.channelId);
  const schema = reader.schemasById.get(channel.schemaId);
  if (channel.messageEncoding !== "cdr") throw new Error(`${channel.topic}: encoding ${channel.messageEncoding}`);
  if (!schema || schema.encoding !== "ros2msg") throw new Error(`${channel.topic}: no ros2msg schema`);
  let decoder = decoders.get(channel.id);
  if (!decoder) {
    const defs = parse(new TextDecoder().decode(schema.data), { ros2: true });
    decoder = new MessageReader(defs);
    decoders.set(channel.id, decoder);
  }
  const m = decoder.readMessage(msg.data);
  const entry = { topic: channel.topic, type: schema.name, log_time: msg.logTime.toString() };
  if (schema.name === "sensor_msgs/msg/Image") {
    let sum = 0;
    for (const b of m.data) sum = (sum + b) >>> 0;
    Object.assign(entry, {
      sec: m.header.stamp.sec, nanosec: m.header.stamp.nanosec, frame_id: m.header.frame_id,
      height: m.height, width: m.width, encoding: m.encoding, is_bigendian: m.is_bigendian,
      step: m.step, data_length: m.data.length, data_sum: sum,
    });
  } else if (schema.name === "std_msgs/msg/String") {
    entry.data = m.data;
  }
  out.push(entry);
}
await handle.close();
await writeFile(outJson, JSON.stringify({ messages: out }, null, 1));
console.log(`decoded ${out.length} messages`);
