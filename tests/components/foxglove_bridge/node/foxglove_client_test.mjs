// The Foxglove reference client against the bridge: `node foxglove_client_test.mjs ws://HOST:PORT
// [--camera TOPIC] [--odom TOPIC] [--teleop TOPIC] [--linear-x V] [--publish-s S] [--timeout-s S]`.
// With FoxgloveClient of @foxglove/ws-protocol over the `ws` package it
//   1. lists the channels and checks the camera's and /odom's (encoding cdr, schemaEncoding
//      ros2msg, the schema names, a schema text),
//   2. subscribes to both and decodes three messages of each with MessageReader of
//      @foxglove/rosmsg2-serialization (schema parsed by @foxglove/rosmsg as ROS 2): the image's
//      size, encoding and data length, pixels that are not all equal; odometry frames "odom" /
//      "base_link" and a finite pose,
//   3. advertises the teleop topic (geometry_msgs/msg/Twist) and publishes a Twist with
//      linear.x = V at 10 Hz for S seconds (the test checks that it reaches /cmd_vel through
//      cmd_mux),
//   4. does what Foxglove's Parameters panel does (issue 17): getParameters of all names, finds
//      cmd_mux's teleop_timeout_s as "/cmd_mux.teleop_timeout_s", subscribes to its updates,
//      sets it to 0.45 and expects the new value both as the answer and as an update; an out of
//      range value (-1) is refused with a status and the value stays.
// Prints one JSON line (the summary) on stdout; exit 0 when every check passed, 1 otherwise.
// Run from the folder holding node_modules (the build tree's node_web).
import WebSocket from "ws";
// The packages are CommonJS: their exports come through the default import.
import wsProtocol from "@foxglove/ws-protocol";
import serialization from "@foxglove/rosmsg2-serialization";
import rosmsg from "@foxglove/rosmsg";

const { FoxgloveClient, StatusLevel } = wsProtocol;
const { MessageReader, MessageWriter } = serialization;
const { parse } = rosmsg;

function parseArgs(argv) {
  const o = { url: "", camera: "/camera/image_raw", odom: "/odom", teleop: "/teleop/cmd_vel", linearX: 0.123,
              publishS: 3, timeoutS: 20 };
  const rest = argv.slice(2);
  for (let i = 0; i < rest.length; ++i) {
    const a = rest[i];
    const next = () => {
      if (i + 1 >= rest.length) throw new Error(`${a} needs a value`);
      return rest[++i];
    };
    if (a === "--camera") o.camera = next();
    else if (a === "--odom") o.odom = next();
    else if (a === "--teleop") o.teleop = next();
    else if (a === "--linear-x") o.linearX = Number(next());
    else if (a === "--publish-s") o.publishS = Number(next());
    else if (a === "--timeout-s") o.timeoutS = Number(next());
    else if (!o.url) o.url = a;
    else throw new Error(`unexpected argument ${a}`);
  }
  if (!o.url.startsWith("ws://")) throw new Error("usage: foxglove_client_test.mjs ws://HOST:PORT [options]");
  return o;
}

const opts = parseArgs(process.argv);
const summary = { ok: false, url: opts.url, channels: 0, server: null, camera: null, odom: null, parameters: null,
                  teleop: { topic: opts.teleop, linear_x: opts.linearX, published: 0 }, statuses: [], failures: [] };
const fail = (what) => summary.failures.push(what);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Resolves once pred() holds (checked every 20 ms), false after ms.
async function until(pred, ms) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    if (pred()) return true;
    await sleep(20);
  }
  return pred();
}

const channels = new Map();  // topic -> Channel
const decoded = new Map();   // subscription id -> { topic, reader, messages: [] }
const errors = [];
let serverInfo = null;
let closed = false;

const ws = new WebSocket(opts.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
client.on("serverInfo", (info) => { serverInfo = info; });
client.on("advertise", (list) => { for (const c of list) channels.set(c.topic, c); });
client.on("unadvertise", (ids) => { for (const [t, c] of channels) if (ids.includes(c.id)) channels.delete(t); });
client.on("status", (s) => summary.statuses.push({ level: s.level, message: s.message }));
client.on("error", (e) => errors.push(String(e?.message ?? e)));
client.on("close", () => { closed = true; });
const parameterAnswers = [];  // every parameterValues message, in order
client.on("parameterValues", (m) => parameterAnswers.push(m));
client.on("message", ({ subscriptionId, data }) => {
  const sub = decoded.get(subscriptionId);
  if (!sub || sub.messages.length >= 3) return;
  try {
    sub.messages.push(sub.reader.readMessage(data));
  } catch (e) {
    sub.decodeErrors.push(String(e?.message ?? e));
  }
});

function checkChannel(topic, schemaName) {
  const c = channels.get(topic);
  if (!c) {
    fail(`no channel ${topic} among ${channels.size}: ${[...channels.keys()].join(", ")}`);
    return null;
  }
  if (c.encoding !== "cdr") fail(`${topic}: encoding ${c.encoding}, expected cdr`);
  if (c.schemaEncoding !== "ros2msg") fail(`${topic}: schemaEncoding ${c.schemaEncoding}, expected ros2msg`);
  if (c.schemaName !== schemaName) fail(`${topic}: schemaName ${c.schemaName}, expected ${schemaName}`);
  if (!c.schema || c.schema.length === 0) fail(`${topic}: empty schema text`);
  return c;
}

function subscribe(channel) {
  let reader;
  try {
    reader = new MessageReader(parse(channel.schema, { ros2: true }));
  } catch (e) {
    fail(`${channel.topic}: the schema does not parse as ROS 2: ${e?.message ?? e}`);
    return null;
  }
  const id = client.subscribe(channel.id);
  const sub = { topic: channel.topic, reader, messages: [], decodeErrors: [] };
  decoded.set(id, sub);
  return sub;
}

function checkImages(sub) {
  const out = { topic: sub.topic, decoded: sub.messages.length, decode_errors: sub.decodeErrors };
  for (const [i, m] of sub.messages.entries()) {
    const bpp = { rgb8: 3, bgr8: 3, mono8: 1, rgba8: 4, bgra8: 4 }[m.encoding];
    if (i === 0) Object.assign(out, { width: m.width, height: m.height, encoding: m.encoding, step: m.step,
                                      bytes: m.data?.length, frame_id: m.header?.frame_id });
    if (!(m.width > 0 && m.height > 0)) fail(`${sub.topic}[${i}]: size ${m.width}x${m.height}`);
    if (bpp === undefined) fail(`${sub.topic}[${i}]: unexpected encoding ${m.encoding}`);
    else if (m.step < m.width * bpp) fail(`${sub.topic}[${i}]: step ${m.step} < width ${m.width} x ${bpp}`);
    if (!m.data || m.data.length !== m.step * m.height) {
      fail(`${sub.topic}[${i}]: data length ${m.data?.length} != step ${m.step} x height ${m.height}`);
      continue;
    }
    let distinct = false;
    for (let k = 1; k < m.data.length && !distinct; ++k) distinct = m.data[k] !== m.data[0];
    if (!distinct) fail(`${sub.topic}[${i}]: every pixel byte is ${m.data[0]}`);
    if (i === 0) out.pixels_differ = distinct;
  }
  if (sub.messages.length < 3) fail(`${sub.topic}: decoded ${sub.messages.length} of 3 messages`);
  return out;
}

function checkOdometry(sub) {
  const out = { topic: sub.topic, decoded: sub.messages.length, decode_errors: sub.decodeErrors };
  for (const [i, m] of sub.messages.entries()) {
    const p = m.pose?.pose?.position;
    const q = m.pose?.pose?.orientation;
    if (i === 0) Object.assign(out, { frame_id: m.header?.frame_id, child_frame_id: m.child_frame_id,
                                      x: p?.x, y: p?.y });
    if (m.header?.frame_id !== "odom") fail(`${sub.topic}[${i}]: frame_id "${m.header?.frame_id}", expected "odom"`);
    if (m.child_frame_id !== "base_link") fail(`${sub.topic}[${i}]: child_frame_id "${m.child_frame_id}", expected "base_link"`);
    const values = [p?.x, p?.y, p?.z, q?.x, q?.y, q?.z, q?.w];
    if (!values.every(Number.isFinite)) fail(`${sub.topic}[${i}]: pose not finite: ${JSON.stringify(values)}`);
    else if (Math.abs(Math.hypot(q.x, q.y, q.z, q.w) - 1) > 1e-3) fail(`${sub.topic}[${i}]: orientation not a unit quaternion`);
  }
  if (sub.messages.length < 3) fail(`${sub.topic}: decoded ${sub.messages.length} of 3 messages`);
  return out;
}

// The Twist schema as the bridge advertises it for a Twist topic (the schema it checks
// against), else the ROS 2 definition written out.
function twistSchema() {
  for (const c of channels.values()) {
    if (c.schemaName === "geometry_msgs/msg/Twist" && c.schema) return c.schema;
  }
  return "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n" +
         "================================================================================\n" +
         "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";
}

async function main() {
  if (!(await until(() => serverInfo !== null || closed, opts.timeoutS * 1000 / 2))) {
    fail("no serverInfo from the bridge");
    return;
  }
  if (closed) {
    fail("the bridge closed the connection");
    return;
  }
  summary.server = { name: serverInfo.name, capabilities: serverInfo.capabilities };
  if (!serverInfo.capabilities.includes("clientPublish")) fail("serverInfo lacks the clientPublish capability");
  // Channels come from DDS discovery: wait until both topics are advertised.
  await until(() => channels.has(opts.camera) && channels.has(opts.odom), opts.timeoutS * 1000 / 2);
  summary.channels = channels.size;
  const camera = checkChannel(opts.camera, "sensor_msgs/msg/Image");
  const odom = checkChannel(opts.odom, "nav_msgs/msg/Odometry");
  const camSub = camera ? subscribe(camera) : null;
  const odomSub = odom ? subscribe(odom) : null;
  await until(() => (!camSub || camSub.messages.length >= 3) && (!odomSub || odomSub.messages.length >= 3),
              opts.timeoutS * 1000 / 2);
  if (camSub) summary.camera = checkImages(camSub);
  if (odomSub) summary.odom = checkOdometry(odomSub);

  // Publish on the teleop topic.
  const writer = new MessageWriter(parse(twistSchema(), { ros2: true }));
  const channelId = client.advertise({ topic: opts.teleop, encoding: "cdr", schemaName: "geometry_msgs/msg/Twist",
                                       schema: twistSchema(), schemaEncoding: "ros2msg" });
  const bytes = writer.writeMessage({ linear: { x: opts.linearX, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0 } });
  const end = Date.now() + opts.publishS * 1000;
  while (Date.now() < end && !closed) {
    client.sendMessage(channelId, bytes);
    ++summary.teleop.published;
    await sleep(100);
  }
  client.unadvertise(channelId);
  await sleep(200);
  const refused = summary.statuses.filter((s) => s.level >= StatusLevel.WARNING && s.message.includes(opts.teleop));
  if (refused.length > 0) fail(`the bridge refused ${opts.teleop}: ${refused[0].message}`);
  if (closed) fail("the bridge closed the connection");
  await checkParameters();
}

// What Foxglove's Parameters panel does, with the reference client's calls.
async function checkParameters() {
  const name = "/cmd_mux.teleop_timeout_s";
  const out = { listed: 0, name, before: null, answer: null, update: null, refused: null, after_refusal: null };
  summary.parameters = out;
  if (!serverInfo.capabilities.includes("parameters")) fail("serverInfo lacks the parameters capability");
  if (!serverInfo.capabilities.includes("parametersSubscribe")) fail("serverInfo lacks the parametersSubscribe capability");
  const answer = async (id) => {
    await until(() => parameterAnswers.some((m) => m.id === id), 8000);
    return parameterAnswers.find((m) => m.id === id);
  };
  client.getParameters([], "all");
  const all = await answer("all");
  if (!all) return fail("no parameterValues answer to getParameters([])");
  out.listed = all.parameters.length;
  const before = all.parameters.find((p) => p.name === name);
  if (!before) return fail(`${name} not among ${all.parameters.length} parameters: ${all.parameters.slice(0, 8).map((p) => p.name).join(", ")}`);
  out.before = before.value;
  client.subscribeParameterUpdates([name]);
  await sleep(200);
  const updatesFrom = parameterAnswers.length;
  client.setParameters([{ name, value: 0.45 }], "set");
  const set = await answer("set");
  out.answer = set?.parameters.find((p) => p.name === name)?.value ?? null;
  if (out.answer !== 0.45) fail(`setParameters answered ${JSON.stringify(set)}, expected ${name} = 0.45`);
  await until(() => parameterAnswers.slice(updatesFrom).some((m) => m.id === undefined &&
                                                              m.parameters.some((p) => p.name === name)), 8000);
  const update = parameterAnswers.slice(updatesFrom).find((m) => m.id === undefined && m.parameters.some((p) => p.name === name));
  out.update = update?.parameters.find((p) => p.name === name)?.value ?? null;
  if (out.update !== 0.45) fail(`no update of ${name} to 0.45 after subscribeParameterUpdates (got ${JSON.stringify(update)})`);
  const statusesFrom = summary.statuses.length;
  client.setParameters([{ name, value: -1.0 }], "bad");
  await answer("bad");
  await until(() => summary.statuses.length > statusesFrom, 3000);
  const refusal = summary.statuses.slice(statusesFrom).find((s) => s.level >= StatusLevel.WARNING);
  out.refused = refusal?.message ?? null;
  if (!refusal) fail(`setting ${name} = -1 was not refused with a status`);
  client.getParameters([name], "after");
  const after = await answer("after");
  out.after_refusal = after?.parameters.find((p) => p.name === name)?.value ?? null;
  if (out.after_refusal !== 0.45) fail(`${name} is ${out.after_refusal} after the refused set, expected 0.45`);
}

const watchdog = setTimeout(() => {
  fail(`timed out after ${opts.timeoutS} s`);
  finish();
}, opts.timeoutS * 1000 + 5000);

function finish() {
  clearTimeout(watchdog);
  if (errors.length > 0) fail(`client errors: ${errors.slice(0, 3).join("; ")}`);
  summary.ok = summary.failures.length === 0;
  process.stdout.write(JSON.stringify(summary) + "\n");
  try { client.close(); } catch { /* already closed */ }
  process.exit(summary.ok ? 0 : 1);
}

main().catch((e) => fail(`exception: ${e?.stack ?? e}`)).finally(finish);
