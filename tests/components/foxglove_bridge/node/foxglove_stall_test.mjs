// Two misbehaving clients against the bridge: `node foxglove_stall_test.mjs ws://HOST:PORT
// [--camera TOPIC] [--forbidden TOPIC] [--linear-x V] [--stall-s S] [--timeout-s S]`.
//   1. Refusal: FoxgloveClient (@foxglove/ws-protocol over `ws`) advertises FORBIDDEN (default
//      /cmd_vel, off the bridge's allow-list) as geometry_msgs/msg/Twist and expects a status
//      message (warning or error) naming the topic; it then sends Twists with linear.x = V on that
//      channel anyway for 1 s (the test checks that none reaches FORBIDDEN on DDS).
//   2. Stall: a raw `ws` client (subprotocol foxglove.websocket.v1) subscribes to the camera,
//      reads three frames, then stops reading (its socket paused: the kernel's buffers fill and
//      the bridge's queue for it overflows) for S seconds, and drops the connection without a
//      close handshake in the middle of the stream.
// Progress lines on stdout, for the test that watches the DDS side meanwhile:
//   "refusal done", "stalled" (the socket was just paused), "disconnected" (just dropped);
// then one JSON line (the summary). Exit 0 when every check passed, 1 otherwise.
// Run from the folder holding node_modules (the build tree's node_web).
import WebSocket from "ws";
// The packages are CommonJS: their exports come through the default import.
import wsProtocol from "@foxglove/ws-protocol";
import serialization from "@foxglove/rosmsg2-serialization";
import rosmsg from "@foxglove/rosmsg";

const { FoxgloveClient, StatusLevel } = wsProtocol;
const { MessageWriter } = serialization;
const { parse } = rosmsg;

function parseArgs(argv) {
  const o = { url: "", camera: "/camera/image_raw", forbidden: "/cmd_vel", linearX: 0.777, stallS: 5, timeoutS: 30 };
  const rest = argv.slice(2);
  for (let i = 0; i < rest.length; ++i) {
    const a = rest[i];
    const next = () => {
      if (i + 1 >= rest.length) throw new Error(`${a} needs a value`);
      return rest[++i];
    };
    if (a === "--camera") o.camera = next();
    else if (a === "--forbidden") o.forbidden = next();
    else if (a === "--linear-x") o.linearX = Number(next());
    else if (a === "--stall-s") o.stallS = Number(next());
    else if (a === "--timeout-s") o.timeoutS = Number(next());
    else if (!o.url) o.url = a;
    else throw new Error(`unexpected argument ${a}`);
  }
  if (!o.url.startsWith("ws://")) throw new Error("usage: foxglove_stall_test.mjs ws://HOST:PORT [options]");
  return o;
}

const opts = parseArgs(process.argv);
const summary = { ok: false, url: opts.url, refusal: { topic: opts.forbidden, status: null, sent: 0 },
                  stall: { camera: opts.camera, frames_before_stall: 0, frames_total: 0, stall_s: opts.stallS },
                  failures: [] };
const fail = (what) => summary.failures.push(what);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const progress = (line) => process.stdout.write(line + "\n");

async function until(pred, ms) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    if (pred()) return true;
    await sleep(20);
  }
  return pred();
}

const TWIST_SCHEMA = "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n" +
  "================================================================================\n" +
  "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";

async function refusal() {
  const ws = new WebSocket(opts.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  let info = null;
  const statuses = [];
  client.on("serverInfo", (i) => { info = i; });
  client.on("status", (s) => statuses.push(s));
  client.on("error", (e) => fail(`refusal client: ${e?.message ?? e}`));
  if (!(await until(() => info !== null, 10000))) {
    fail("refusal client: no serverInfo");
    return;
  }
  const schema = TWIST_SCHEMA;
  const id = client.advertise({ topic: opts.forbidden, encoding: "cdr", schemaName: "geometry_msgs/msg/Twist",
                                schema, schemaEncoding: "ros2msg" });
  const named = () => statuses.find((s) => s.level >= StatusLevel.WARNING && s.message.includes(opts.forbidden));
  await until(() => named() !== undefined, 5000);
  const s = named();
  if (s) summary.refusal.status = { level: s.level, message: s.message };
  else fail(`no warning or error status naming ${opts.forbidden} after advertising it (statuses: ${JSON.stringify(statuses)})`);
  // Publishing on the refused channel anyway must reach nobody.
  const bytes = new MessageWriter(parse(schema, { ros2: true }))
    .writeMessage({ linear: { x: opts.linearX, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0 } });
  for (let k = 0; k < 20; ++k) {
    client.sendMessage(id, bytes);
    ++summary.refusal.sent;
    await sleep(50);
  }
  await sleep(500);
  client.close();
}

async function stall() {
  const ws = new WebSocket(opts.url, ["foxglove.websocket.v1"]);
  let cameraId = null;
  let frames = 0;
  let error = null;
  ws.binaryType = "nodebuffer";
  ws.on("error", (e) => { error = String(e?.message ?? e); });
  ws.on("message", (data, isBinary) => {
    if (isBinary) {
      if (data.length > 0 && data[0] === 1) ++frames;
      return;
    }
    const m = JSON.parse(data.toString());
    if (m.op === "advertise" && cameraId === null) {
      const c = m.channels.find((ch) => ch.topic === opts.camera);
      if (c) {
        cameraId = c.id;
        ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: c.id }] }));
      }
    }
  });
  if (!(await until(() => frames >= 3 || error !== null, 15000))) {
    fail(`stalled client: ${cameraId === null ? `no channel ${opts.camera}` : `${frames} frames of 3`} before the stall`);
  }
  if (error) fail(`stalled client: ${error}`);
  summary.stall.frames_before_stall = frames;
  ws.pause();
  progress("stalled");
  await sleep(opts.stallS * 1000);
  summary.stall.frames_total = frames;
  ws.terminate();  // no close frame: the TCP connection ends wherever the bridge's stream is
  progress("disconnected");
}

const watchdog = setTimeout(() => {
  fail(`timed out after ${opts.timeoutS} s`);
  finish();
}, opts.timeoutS * 1000);

function finish() {
  clearTimeout(watchdog);
  summary.ok = summary.failures.length === 0;
  process.stdout.write(JSON.stringify(summary) + "\n");
  process.exit(summary.ok ? 0 : 1);
}

async function main() {
  await refusal();
  progress("refusal done");
  await stall();
}

main().catch((e) => fail(`exception: ${e?.stack ?? e}`)).finally(finish);
