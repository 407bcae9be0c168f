// Self-test of cdp.mjs (ctest web_cdp_selftest): a page with known content and one console
// error; the driver must evaluate, screenshot and report that error (and only it).
// usage: node cdp_selftest.mjs OUT.png
import { launch } from "./cdp.mjs";
const out = process.argv[2];
const html = "<html><body style='margin:0;background:#fff'><div id=box style='width:200px;height:100px;background:#f00'></div>" +
  "<p id=t>exabot</p><script>console.error('expected-error-42')</script></body></html>";
const b = await launch({ width: 400, height: 300 });
let ok = true;
const fail = (m) => { console.error("FAIL: " + m); ok = false; };
try {
  const p = await b.open("data:text/html;base64," + Buffer.from(html).toString("base64"));
  if ((await p.evaluate("document.getElementById('t').textContent")) !== "exabot") fail("text not read");
  if ((await p.evaluate("1 + 2")) !== 3) fail("evaluate");
  await p.screenshot(out);
  const errs = p.errors();
  if (errs.length !== 1 || !errs[0].includes("expected-error-42")) fail("errors: " + JSON.stringify(errs));
  let threw = false;
  try { await p.evaluate("undefinedFunction()"); } catch (_) { threw = true; }
  if (!threw) fail("evaluate of a throwing expression did not throw");
} finally {
  await b.close();
}
console.log(JSON.stringify({ ok }));
process.exit(ok ? 0 : 1);
