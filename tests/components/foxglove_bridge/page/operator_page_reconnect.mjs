// The operator page's STOP while the bridge is gone (test_foxglove_bridge_operator_page, second
// case): the page teaches, the test ends the bridge, STOP is clicked while the page is
// disconnected, the test starts the bridge again on the same port, and the page reconnects by
// itself, sends the STOP and shows the mission "stopped". The steps are handed to the C++ side as
// lines "phase: NAME" on stdout; it answers by ending or starting the bridge.
// usage: node operator_page_reconnect.mjs HTTP_URL
// Prints one JSON line {ok, failures, ...} at the end; exit 0 when ok.
import { launch } from "./cdp.mjs";

const [url] = process.argv.slice(2);
const failures = [];
const fail = (m) => { failures.push(m); console.error("FAIL: " + m); };
const phase = (name) => console.log("phase: " + name);
const out = { url };

const b = await launch({ width: 800, height: 900 });
try {
  const p = await b.open(url);
  const wait = async (what, expr, ms = 15000) => {
    try { return await p.waitFor(expr, ms); } catch (e) { fail(what + " (" + e.message + ")"); return null; }
  };
  await wait("connected", "exabot.state.conn === 'connected' && exabot.state.capabilities.length > 0");
  await wait("a /mission/status", "exabot.state.status !== null");
  await p.evaluate("document.getElementById('btn-start-teach').click()");
  await wait("the page shows 'teaching'", "document.getElementById('st-state').textContent === 'teaching'");
  phase("teaching");  // the test ends the bridge now
  await wait("the page sees the bridge gone", "exabot.state.conn !== 'connected'", 20000);
  out.conn_text_disconnected = await p.evaluate("document.getElementById('conn').textContent");
  await p.evaluate("document.getElementById('stop').click()");
  out.stops_sent_while_disconnected = await p.evaluate("exabot.state.stopsSent");
  phase("stop_pressed");  // the test starts the bridge again
  await wait("reconnected", "exabot.state.conn === 'connected'", 30000);
  await wait("the STOP sent after reconnecting", "exabot.state.stopsSent >= 1", 10000);
  await wait("the page shows 'stopped'", "document.getElementById('st-state').textContent === 'stopped'", 15000);
  out.state_after = await p.evaluate("document.getElementById('st-state').textContent");
  out.message_after = await p.evaluate("document.getElementById('st-message').textContent");
  out.stop_repeats = await p.evaluate("exabot.state.stopRepeats");
  // Only the refused connections while the bridge was gone may be in the console.
  out.errors = p.errors().filter((e) => !/WebSocket connection to .* failed/.test(e));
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
