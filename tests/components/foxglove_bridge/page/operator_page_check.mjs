// The operator page in headless Chromium (tests/web/cdp.mjs) against a running simulated mission
// (test_foxglove_bridge_operator_page starts it and watches DDS): the page connects, shows camera
// frames and the mission status, "Start teach" makes the mission teach (its map shows "start"),
// "Start path edge" makes the path follower the active primitive and the page shows its overlay
// instead of the camera, the on-screen pad drives the robot (a mouse button held on the forward
// arrow: teleop wins); End path edge, Name place "hall" and Save map make the page's map the saved
// start -> hall; Go to place sends a goal the mission answers; then, driving with the pad again,
// STOP is clicked: the mission's state on the page becomes "stopped" and the page is back on the
// plain camera. Takes a screenshot while driving and one at
// phone width; reports the camera's place in the screenshot for the C++ side.
// usage: node operator_page_check.mjs HTTP_URL DESKTOP_PNG PHONE_PNG
// Prints one JSON line {ok, failures, camera_rect, status_text, ...}; exit 0 when ok.
import { launch } from "./cdp.mjs";

const [url, desktopPng, phonePng] = process.argv.slice(2);
const DRIVE_MS = 2000;  // pad held this long before STOP: the robot moves some 0.4 m at the page's 0.2 m/s
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const failures = [];
const fail = (m) => { failures.push(m); console.error("FAIL: " + m); };
const out = { url };

const b = await launch({ width: 1100, height: 900 });
try {
  const p = await b.open(url);
  const text = (id) => p.evaluate(`document.getElementById(${JSON.stringify(id)}).textContent`);
  const wait = async (what, expr, ms = 15000) => {
    try { return await p.waitFor(expr, ms); } catch (e) { fail(what + " (" + e.message + ")"); return null; }
  };
  out.title = await p.evaluate("document.title");
  await wait("connected to the bridge", "exabot.state.conn === 'connected' && exabot.state.capabilities.length > 0");
  await wait("a /mission/status", "exabot.state.status !== null");
  await wait("a /mission/map", "exabot.state.map !== null");
  await wait("camera frames shown", "exabot.state.frames >= 3 && document.getElementById('camera').naturalWidth > 0");
  out.camera_topic = await p.evaluate("exabot.state.cameraTopic");
  out.state_before = await text("st-state");
  if (out.state_before !== "idle") fail(`the page shows state '${out.state_before}', the mission is idle`);

  // Start teach (no place name: the mission's start_place "start").
  await p.evaluate("document.getElementById('btn-start-teach').click()");
  await wait("the page shows 'teaching'", "document.getElementById('st-state').textContent === 'teaching'");
  await wait("the map shows the place 'start'",
    "[...document.querySelectorAll('#map text')].some((t) => t.textContent === 'start')");
  out.state_teaching = await text("st-state");
  out.places_teaching = await text("st-places");

  // Start path edge: the path follower drives, the page switches to its overlay.
  await p.evaluate("document.getElementById('btn-start-path').click()");
  await wait("the page shows the path follower active", "document.getElementById('st-primitive').textContent === 'path_follower'");
  await wait("the page shows the path follower's overlay",
    "exabot.state.cameraTopic === '/path_follower/debug_image/compressed'");
  const overlayFrames = await p.evaluate("exabot.state.frames");
  await wait("overlay frames shown", `exabot.state.frames >= ${overlayFrames + 3}`);
  out.overlay_topic = await p.evaluate("exabot.state.cameraTopic");

  // Drive: the left mouse button held on the pad's forward arrow (teleop wins over the path
  // follower), with the overlay on screen.
  let up = null;
  const holdPad = async () => {
    await p.evaluate("document.querySelector('#pad button[data-dir=up]').scrollIntoView({block: 'center'})");
    up = await p.evaluate("(() => { const r = document.querySelector('#pad button[data-dir=up]').getBoundingClientRect();" +
      " return {x: r.x + r.width / 2, y: r.y + r.height / 2}; })()");
    await p.send("Input.dispatchMouseEvent", { type: "mouseMoved", x: up.x, y: up.y });
    await p.send("Input.dispatchMouseEvent", { type: "mousePressed", x: up.x, y: up.y, button: "left", buttons: 1, clickCount: 1 });
    await wait("the pad button is held", "document.querySelector('#pad button[data-dir=up]').classList.contains('held')", 3000);
  };
  const releasePad = () =>
    p.send("Input.dispatchMouseEvent", { type: "mouseReleased", x: up.x, y: up.y, button: "left", buttons: 0, clickCount: 1 });
  await holdPad();
  await sleep(1500);
  await p.evaluate("window.scrollTo(0, 0)");
  await sleep(200);
  out.camera_rect = await p.evaluate("(() => { const r = document.getElementById('camera').getBoundingClientRect();" +
    " return {x: Math.round(r.x), y: Math.round(r.y), width: Math.round(r.width), height: Math.round(r.height)}; })()");
  out.frames_before_screenshot = await p.evaluate("exabot.state.frames");
  await p.screenshot(desktopPng);
  out.status_text = await p.evaluate("document.getElementById('status-panel').innerText");
  await releasePad();
  await wait("the pad is released", "!document.querySelector('#pad button.held')", 3000);

  // End path edge, name the place, save: the map on the page is the saved one.
  await p.evaluate("document.getElementById('btn-end-path').click()");
  await wait("the path edge ended at place_1", "document.getElementById('st-places').textContent.startsWith('place_1')");
  await p.evaluate("document.getElementById('place-name').value = 'hall'; document.getElementById('btn-name').click()");
  await wait("the place is named hall", "document.getElementById('st-places').textContent.startsWith('hall')");
  await p.evaluate("document.getElementById('btn-save').click()");
  await wait("the map is saved", "document.getElementById('st-message').textContent.startsWith('map saved to')");
  await wait("the map view shows start -> hall from the saved map",
    "exabot.state.map.map_path !== '' && exabot.state.map.edge_ids.length === 1 && " +
    "['start', 'hall'].every((n) => [...document.querySelectorAll('#map text')].some((t) => t.textContent === n))");
  out.map_path = await p.evaluate("exabot.state.map.map_path");
  out.map_edge_label = await p.evaluate("[...document.querySelectorAll('#map text')].map((t) => t.textContent).find((t) => t.startsWith('e'))");
  out.goal_places = await p.evaluate("[...document.getElementById('goal-place').options].map((o) => o.value)");
  // Go to place: the goal reaches the mission, which answers on the page (it is still teaching).
  const messageBefore = await text("st-message");
  await p.evaluate("document.getElementById('goal-place').value = 'start'; document.getElementById('btn-goto').click()");
  await wait("the mission answered the goal", `document.getElementById('st-message').textContent !== ${JSON.stringify(messageBefore)}`);
  out.goal_message = await text("st-message");

  // Drive again, and STOP while driving.
  await holdPad();
  await sleep(DRIVE_MS);

  // STOP (the mouse button is still down on the pad: the stop must win anyway).
  await p.evaluate("document.getElementById('stop').click()");
  await wait("the page shows 'stopped'", "document.getElementById('st-state').textContent === 'stopped'");
  await sleep(1500);  // the stop sequence: zero Twists at 10 Hz for 1 s
  out.state_after_stop = await text("st-state");
  out.stops_sent = await p.evaluate("exabot.state.stopsSent");
  out.stop_repeats = await p.evaluate("exabot.state.stopRepeats");
  out.zero_twists_sent = await p.evaluate("exabot.state.twistsSent");
  if (out.zero_twists_sent < 10) fail(`the stop sent ${out.zero_twists_sent} zero Twists, want 10`);
  out.message_after_stop = await text("st-message");
  out.camera_topic_after_stop = await p.evaluate("exabot.state.cameraTopic");
  if (out.camera_topic_after_stop !== "/camera/image_raw/compressed") fail("after the STOP the page shows " + out.camera_topic_after_stop);
  await releasePad();

  // Phone width: nothing wider than the screen, STOP on screen.
  await p.send("Emulation.setDeviceMetricsOverride", { width: 390, height: 844, deviceScaleFactor: 2, mobile: true });
  await sleep(300);
  out.phone = await p.evaluate("(() => { const s = document.getElementById('stop').getBoundingClientRect();" +
    " return {scroll_width: document.documentElement.scrollWidth, inner_width: innerWidth," +
    " stop_visible: s.right <= innerWidth && s.bottom <= innerHeight && s.width >= 80}; })()");
  if (out.phone.scroll_width > out.phone.inner_width) fail(`at phone width the page is ${out.phone.scroll_width} px wide (screen ${out.phone.inner_width})`);
  if (!out.phone.stop_visible) fail("at phone width STOP is not fully on screen");
  await p.screenshot(phonePng);

  out.errors = p.errors();
  if (out.errors.length) fail("console errors: " + JSON.stringify(out.errors));
} catch (e) {
  fail("exception: " + (e && e.stack ? e.stack : e));
} finally {
  await b.close();
}
out.failures = failures;
out.ok = failures.length === 0;
console.log(JSON.stringify(out));
process.exit(out.ok ? 0 : 1);
