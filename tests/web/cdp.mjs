// A small driver for headless Chromium over the DevTools protocol (CDP), for the tests of the
// operator page and the run reports. Needs the npm package `ws` (fixture web_node).
//
//   import { launch } from "./cdp.mjs";
//   const b = await launch({ width: 1280, height: 800 });
//   const p = await b.open("http://127.0.0.1:8765/");   // resolves after the load event
//   await p.evaluate("document.title");                 // the value, JSON-serialisable
//   await p.screenshot("/tmp/page.png");                // PNG of the viewport
//   p.errors();                                         // console.error, uncaught exceptions, failed loads
//   await b.close();
//
// CHROMIUM (environment) overrides the browser binary (default /usr/bin/chromium).
import { spawn } from "node:child_process";
import { mkdtempSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import WebSocket from "ws";

class Connection {
  constructor(url) {
    this.ws = new WebSocket(url, { perMessageDeflate: false, maxPayload: 256 * 1024 * 1024 });
    this.nextId = 1;
    this.pending = new Map();
    this.listeners = [];
    this.opened = new Promise((resolve, reject) => {
      this.ws.once("open", resolve);
      this.ws.once("error", reject);
    });
    this.ws.on("message", (data) => {
      const msg = JSON.parse(data.toString());
      if (msg.id !== undefined && this.pending.has(msg.id)) {
        const { resolve, reject, method } = this.pending.get(msg.id);
        this.pending.delete(msg.id);
        if (msg.error) reject(new Error(`${method}: ${msg.error.message}`));
        else resolve(msg.result);
      } else if (msg.method) {
        for (const l of this.listeners) l(msg);
      }
    });
  }
  send(method, params = {}, sessionId = undefined) {
    const id = this.nextId++;
    const body = { id, method, params };
    if (sessionId) body.sessionId = sessionId;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, method });
      this.ws.send(JSON.stringify(body));
    });
  }
  on(listener) { this.listeners.push(listener); }
  close() { this.ws.close(); }
}

class Page {
  constructor(conn, sessionId) {
    this.conn = conn;
    this.sessionId = sessionId;
    this.errorList = [];
    this.loadWaiters = [];
    conn.on((msg) => {
      if (msg.sessionId !== sessionId) return;
      const p = msg.params || {};
      if (msg.method === "Runtime.consoleAPICalled" && (p.type === "error" || p.type === "assert")) {
        this.errorList.push("console." + p.type + ": " + (p.args || []).map((a) => a.value ?? a.description ?? "").join(" "));
      } else if (msg.method === "Runtime.exceptionThrown") {
        const d = p.exceptionDetails || {};
        this.errorList.push("exception: " + ((d.exception && d.exception.description) || d.text || "?"));
      } else if (msg.method === "Log.entryAdded" && p.entry && p.entry.level === "error") {
        this.errorList.push("log: " + p.entry.text + (p.entry.url ? " (" + p.entry.url + ")" : ""));
      } else if (msg.method === "Page.loadEventFired") {
        for (const w of this.loadWaiters.splice(0)) w();
      }
    });
  }
  send(method, params) { return this.conn.send(method, params, this.sessionId); }
  async navigate(url, timeoutMs = 15000) {
    const loaded = new Promise((resolve, reject) => {
      const t = setTimeout(() => reject(new Error(`cdp: ${url} did not load within ${timeoutMs} ms`)), timeoutMs);
      this.loadWaiters.push(() => { clearTimeout(t); resolve(); });
    });
    const r = await this.send("Page.navigate", { url });
    if (r.errorText) throw new Error(`cdp: loading ${url} failed: ${r.errorText}`);
    await loaded;
  }
  // Evaluates expr in the page (awaiting a promise it returns) and returns its value.
  async evaluate(expr) {
    const r = await this.send("Runtime.evaluate", { expression: expr, awaitPromise: true, returnByValue: true });
    if (r.exceptionDetails) {
      const d = r.exceptionDetails;
      throw new Error(`cdp: evaluate(${expr}) threw: ${(d.exception && d.exception.description) || d.text}`);
    }
    return r.result.value;
  }
  // Polls expr until it is truthy; returns its value, or throws after timeoutMs.
  async waitFor(expr, timeoutMs = 10000, intervalMs = 100) {
    const end = Date.now() + timeoutMs;
    for (;;) {
      const v = await this.evaluate(expr);
      if (v) return v;
      if (Date.now() > end) throw new Error(`cdp: waited ${timeoutMs} ms for ${expr}`);
      await new Promise((r) => setTimeout(r, intervalMs));
    }
  }
  async screenshot(file) {
    const r = await this.send("Page.captureScreenshot", { format: "png" });
    writeFileSync(file, Buffer.from(r.data, "base64"));
  }
  errors() { return this.errorList.slice(); }
}

export async function launch({ width = 1280, height = 800, timeoutMs = 20000 } = {}) {
  const profile = mkdtempSync(join(tmpdir(), "exabot-chromium-"));
  const binary = process.env.CHROMIUM || "/usr/bin/chromium";
  const proc = spawn(binary, [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
    "--no-default-browser-check", "--disable-extensions", "--disable-background-networking",
    "--remote-debugging-port=0", `--user-data-dir=${profile}`, `--window-size=${width},${height}`, "about:blank",
  ], { stdio: ["ignore", "ignore", "pipe"] });
  const wsUrl = await new Promise((resolve, reject) => {
    let text = "";
    const t = setTimeout(() => reject(new Error(`cdp: ${binary} gave no DevTools address in ${timeoutMs} ms: ${text.slice(-500)}`)), timeoutMs);
    proc.stderr.on("data", (d) => {
      text += d.toString();
      const m = text.match(/DevTools listening on (ws:\/\/\S+)/);
      if (m) { clearTimeout(t); resolve(m[1]); }
    });
    proc.once("exit", (code) => { clearTimeout(t); reject(new Error(`cdp: ${binary} exited (${code}): ${text.slice(-500)}`)); });
    proc.once("error", (e) => { clearTimeout(t); reject(new Error(`cdp: cannot start ${binary}: ${e.message}`)); });
  });
  const conn = new Connection(wsUrl);
  await conn.opened;
  const browser = {
    async open(url, loadTimeoutMs = 15000) {
      const { targetId } = await conn.send("Target.createTarget", { url: "about:blank" });
      const { sessionId } = await conn.send("Target.attachToTarget", { targetId, flatten: true });
      const page = new Page(conn, sessionId);
      await page.send("Page.enable");
      await page.send("Runtime.enable");
      await page.send("Log.enable");
      await page.send("Emulation.setDeviceMetricsOverride", { width, height, deviceScaleFactor: 1, mobile: false });
      await page.navigate(url, loadTimeoutMs);
      return page;
    },
    async close() {
      try { await conn.send("Browser.close"); } catch (_) { /* already gone */ }
      conn.close();
      await new Promise((r) => { if (proc.exitCode !== null) r(); else { proc.once("exit", r); setTimeout(() => { proc.kill("SIGKILL"); r(); }, 3000); } });
      rmSync(profile, { recursive: true, force: true });
    },
  };
  return browser;
}
