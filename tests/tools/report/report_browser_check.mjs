// A run report (tools/report) in headless Chromium (tests/web/cdp.mjs): the page loads from
// file:// without a console error and without loading anything (every resource a data: URI),
// holds its six sections, plots with drawn lines, decoded frames and a parameter table; a
// screenshot is written for the PNG check (report_png_check).
// usage: node report_browser_check.mjs REPORT.html OUT.png MIN_FRAMES
import { launch } from "./cdp.mjs";
import { pathToFileURL } from "node:url";

const [file, png, minFramesText] = process.argv.slice(2);
const minFrames = Number(minFramesText ?? "1");
const b = await launch({ width: 1200, height: 1600 });
const failures = [];
const fail = (m) => failures.push(m);
let facts = {};
try {
  const p = await b.open(pathToFileURL(file).href);
  facts = await p.evaluate(`(async () => {
    const imgs = [...document.querySelectorAll("img")];
    await Promise.all(imgs.map((i) => i.decode().catch(() => null)));
    const pointsOf = (pl) => (pl.getAttribute("points") || "").trim().split(/\\s+/).filter((s) => s.includes(",")).length;
    const section = (id) => document.getElementById(id);
    const plotsIn = (id) => [...(section(id)?.querySelectorAll("svg") || [])].map((s) =>
      [...s.querySelectorAll("polyline")].filter((pl) => pointsOf(pl) >= 2).length);
    return {
      title: document.title,
      sections: [...document.querySelectorAll("section")].map((s) => s.id),
      svgs: document.querySelectorAll("svg").length,
      lines: [...document.querySelectorAll("polyline")].filter((pl) => pointsOf(pl) >= 2).length,
      plots: { trajectories: plotsIn("trajectories"), errors: plotsIn("errors"), confidence: plotsIn("confidence") },
      images: imgs.map((i) => ({ w: i.naturalWidth, h: i.naturalHeight, data: i.src.startsWith("data:image/jpeg;base64,") })),
      parameterRows: section("parameters")?.querySelectorAll("tbody tr").length ?? 0,
      resources: performance.getEntriesByType("resource").map((r) => r.name).filter((n) => !n.startsWith("data:")),
      height: document.documentElement.scrollHeight,
    };
  })()`);
  for (const id of ["summary", "trajectories", "errors", "confidence", "frames", "parameters"]) {
    if (!facts.sections.includes(id)) fail("no section " + id);
  }
  for (const [id, plots] of Object.entries(facts.plots)) {
    if (plots.length === 0) fail(id + ": no plot");
    plots.forEach((n, k) => { if (n === 0) fail(id + ": plot " + k + " has no line with points"); });
  }
  if (facts.images.length < minFrames) fail(`${facts.images.length} frames, expected at least ${minFrames}`);
  facts.images.forEach((i, k) => {
    if (!(i.w > 0 && i.h > 0)) fail("frame " + k + " not decoded");
    if (!i.data) fail("frame " + k + " is not a JPEG data URI");
  });
  if (facts.parameterRows < 3) fail(`parameter table has ${facts.parameterRows} rows`);
  if (facts.resources.length) fail("loaded from elsewhere: " + facts.resources.join(", "));
  await p.screenshot(png);
  const errors = p.errors();
  if (errors.length) fail("console: " + errors.join(" | "));
} catch (e) {
  fail(String(e && e.stack ? e.stack : e));
} finally {
  await b.close();
}
console.log(JSON.stringify({ ok: failures.length === 0, failures, facts: { ...facts, images: facts.images?.length } }));
process.exit(failures.length === 0 ? 0 : 1);
