// The operator page's CDR code (components/foxglove_bridge/web/index.html, its "CDR" part) against
// the Foxglove reference codec @foxglove/rosmsg2-serialization: every message the page reads is
// written by the reference writer and decoded by the page; every message the page writes is read
// by the reference reader. Values chosen to catch alignment slips (odd-length strings before
// u32/f32/f64 fields, empty and non-empty sequences, non-ASCII text the page writes).
// usage: node page_cdr_check.mjs INDEX_HTML      (run from the folder holding node_modules)
import { readFileSync } from "node:fs";
import { parse } from "@foxglove/rosmsg";
import { MessageReader, MessageWriter } from "@foxglove/rosmsg2-serialization";

const html = readFileSync(process.argv[2], "utf8");
const begin = html.indexOf("// ---------------------------------------------------------------- CDR");
const end = html.indexOf("// ---------------------------------------------------------------- Foxglove WebSocket client");
if (begin < 0 || end < begin) { console.error("FAIL: the page's CDR part (its section markers) not found"); process.exit(1); }
const page = new Function(html.slice(begin, end) + "\nreturn { CdrReader, CdrWriter, decodeMessage, encode, PUBLISH };")();

const SEP = "\n" + "=".repeat(80) + "\n";
const HEADER = "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id" + SEP +
  "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec";
const DEFS = {
  "exabot_msgs/msg/MissionStatus": "std_msgs/Header header\nstring state\nstring active_primitive\nuint32 edge_index\n" +
    "uint32 edge_count\nuint32 edge_id\nstring from_place\nstring to_place\nfloat32 edge_distance_m\nfloat32 edge_length_m\n" +
    "float32 distance_left_m\nfloat32 confidence\nuint32 loop\nuint32 replans\nstring goal\nstring message" + SEP + HEADER,
  "exabot_msgs/msg/MissionRoute": "std_msgs/Header header\nstring goal\nuint32[] edge_ids\nstring[] places\n" +
    "string[] primitives\nfloat32 length_m\nuint32 replans" + SEP + HEADER,
  "exabot_msgs/msg/MissionMap": "std_msgs/Header header\nstring map_path\nuint32[] node_ids\nstring[] node_names\n" +
    "uint32[] edge_ids\nuint32[] edge_from\nuint32[] edge_to\nstring[] edge_primitives\nfloat32[] edge_lengths_m" + SEP + HEADER,
  "sensor_msgs/msg/CompressedImage": "std_msgs/Header header\nstring format\nuint8[] data" + SEP + HEADER,
  "std_msgs/msg/String": "string data",
  "geometry_msgs/msg/Twist": "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular" + SEP +
    "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z",
  "exabot_msgs/msg/TeachCommand": "std_msgs/Header header\nuint8 command\nstring argument\nfloat32 length_m\n" +
    "uint32[] edge_ids\nfloat32 azimuth_offset_rad" + SEP + HEADER,
};
const defs = (name) => parse(DEFS[name], { ros2: true });
const f32 = (v) => Math.fround(v);

let failures = 0, checks = 0;
function same(what, got, want) {
  checks++;
  const g = JSON.stringify(got, (k, v) => (v instanceof Uint8Array ? Array.from(v) : v));
  const w = JSON.stringify(want, (k, v) => (v instanceof Uint8Array ? Array.from(v) : v));
  if (g !== w) { failures++; console.error(`FAIL: ${what}\n  got  ${g}\n  want ${w}`); }
}

// Reference writer -> page reader.
const header = { stamp: { sec: 1700000123, nanosec: 456789 }, frame_id: "map" };
const cases = [
  ["exabot_msgs/msg/MissionStatus", { header, state: "going", active_primitive: "landmark_navigator", edge_index: 1,
    edge_count: 3, edge_id: 7, from_place: "cafe_1", to_place: "b", edge_distance_m: f32(1.25), edge_length_m: f32(3.5),
    distance_left_m: f32(4.75), confidence: f32(0.625), loop: 2, replans: 1, goal: "far", message: "x" }],
  ["exabot_msgs/msg/MissionStatus", { header: { stamp: { sec: -1, nanosec: 0 }, frame_id: "" }, state: "", active_primitive: "",
    edge_index: 0, edge_count: 0, edge_id: 0, from_place: "", to_place: "", edge_distance_m: 0, edge_length_m: 0,
    distance_left_m: 0, confidence: 0, loop: 0, replans: 0, goal: "", message: "" }],
  ["exabot_msgs/msg/MissionRoute", { header, goal: "far", edge_ids: [0, 4, 2], places: ["start", "p", "mark_1", "far"],
    primitives: ["landmark_navigator", "path_follower", "path_follower"], length_m: f32(6.9), replans: 3 }],
  ["exabot_msgs/msg/MissionRoute", { header, goal: "", edge_ids: [], places: [], primitives: [], length_m: 0, replans: 0 }],
  ["exabot_msgs/msg/MissionMap", { header, map_path: "/tmp/m1", node_ids: [0, 1, 2], node_names: ["start", "", "far"],
    edge_ids: [0, 1], edge_from: [0, 1], edge_to: [1, 2], edge_primitives: ["landmark_navigator", "path_follower"],
    edge_lengths_m: [f32(1.4), f32(3)] }],
  ["exabot_msgs/msg/MissionMap", { header, map_path: "", node_ids: [], node_names: [], edge_ids: [], edge_from: [],
    edge_to: [], edge_primitives: [], edge_lengths_m: [] }],
  ["sensor_msgs/msg/CompressedImage", { header, format: "jpeg", data: new Uint8Array([0xff, 0xd8, 1, 2, 3, 0xff, 0xd9]) }],
  ["std_msgs/msg/String", { data: "path_follower" }],
];
for (const [name, msg] of cases) {
  const bytes = new MessageWriter(defs(name)).writeMessage(msg);
  let got;
  try { got = page.decodeMessage(name, bytes); } catch (e) { failures++; console.error(`FAIL: ${name}: page threw ${e.message}`); continue; }
  same(`${name} decoded by the page`, got, msg);
}
// Non-ASCII names (UTF-8, length in bytes as Fast DDS writes them): the page's own writer and
// reader agree (the reference writer counts UTF-16 units, so it is not used for these).
{
  const w = new page.CdrWriter();
  w.string("Bäckerei"); w.u32(7); w.string("é"); w.f64(1.5);
  const r = new page.CdrReader(w.bytes());
  same("non-ASCII strings round trip", [r.string(), r.u32(), r.string(), r.f64()], ["Bäckerei", 7, "é", 1.5]);
}
// 8-byte alignment after an odd offset (no message the page uses has it, Twist starts aligned).
try {
  const ab = parse("uint8 a\nfloat64 b\nstring c\nfloat64 d", { ros2: true });
  const bytes = new MessageWriter(ab).writeMessage({ a: 3, b: 2.5, c: "xy", d: -1.25 });
  const r = new page.CdrReader(bytes);
  same("u8 f64 string f64 read by the page", [r.u8(), r.f64(), r.string(), r.f64()], [3, 2.5, "xy", -1.25]);
  const w = new page.CdrWriter();
  w.u8(3); w.f64(2.5); w.string("xy"); w.f64(-1.25);
  same("u8 f64 string f64 written by the page", new MessageReader(ab).readMessage(w.bytes()), { a: 3, b: 2.5, c: "xy", d: -1.25 });
} catch (e) { failures++; console.error("FAIL: u8 f64 string f64: " + e.message); }
// A truncated message is an error, not garbage.
{
  const bytes = new MessageWriter(defs("exabot_msgs/msg/MissionStatus")).writeMessage(cases[0][1]);
  let threw = false;
  try { page.decodeMessage("exabot_msgs/msg/MissionStatus", bytes.subarray(0, bytes.length - 3)); } catch (_) { threw = true; }
  checks++; if (!threw) { failures++; console.error("FAIL: a truncated MissionStatus decoded without error"); }
}

// Page writer -> reference reader (and the same bytes as the reference writer).
const read = (name, bytes) => new MessageReader(defs(name)).readMessage(bytes);
same("Twist written by the page", read("geometry_msgs/msg/Twist", page.encode.twist(0.2, -0.8)),
  { linear: { x: 0.2, y: 0, z: 0 }, angular: { x: 0, y: 0, z: -0.8 } });
same("Twist bytes", Array.from(page.encode.twist(0.2, -0.8)),
  Array.from(new MessageWriter(defs("geometry_msgs/msg/Twist")).writeMessage({ linear: { x: 0.2, y: 0, z: 0 }, angular: { x: 0, y: 0, z: -0.8 } })));
for (const [command, argument] of [[8, ""], [9, "hall"], [10, "start"], [3, ""], [9, "Bäckerei"]]) {
  const bytes = page.encode.teachCommand(command, argument);
  const m = read("exabot_msgs/msg/TeachCommand", bytes);
  same(`TeachCommand ${command} '${argument}' written by the page`,
    { command: m.command, argument: m.argument, length_m: m.length_m, edge_ids: Array.from(m.edge_ids), azimuth_offset_rad: m.azimuth_offset_rad, frame_id: m.header.frame_id },
    { command, argument, length_m: 0, edge_ids: [], azimuth_offset_rad: 0, frame_id: "" });
  const nowSec = Date.now() / 1000;
  checks++;
  if (Math.abs(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 - nowSec) > 5) { failures++; console.error("FAIL: TeachCommand stamp is not now: " + JSON.stringify(m.header.stamp)); }
  same(`TeachCommand ${command} length`, bytes.length, new MessageWriter(defs("exabot_msgs/msg/TeachCommand")).calculateByteSize(m));
}
same("String written by the page", read("std_msgs/msg/String", page.encode.string("far away")), { data: "far away" });
// The page's fallback schemas parse as ROS 2 definitions of the right shape.
for (const [topic, def] of Object.entries(page.PUBLISH)) {
  const parsed = parse(def.schema, { ros2: true });
  checks++;
  if (!parsed.length || !parsed[0].definitions.length) { failures++; console.error(`FAIL: schema of ${topic} does not parse`); }
}

console.log(JSON.stringify({ checks, failures }));
process.exit(failures ? 1 : 0);
