// Loads the page of `hil monitor --http` in headless Chromium (Debian's
// /usr/bin/chromium driven by playwright-core; no browser download) and
// checks that its tables and charts are present and update:
//   node page_check.js URL [SCREENSHOT.png]
// Exit 0: the tables hold the rig's topics and processes, every chart has a
// canvas with data, and two snapshots of the page taken >= 1.5 s apart differ.
"use strict";
const path = require("path");
const fs = require("fs");
const { chromium } = require(path.join(__dirname, "../../tools/web/node_modules/playwright-core"));

const [url, shot] = process.argv.slice(2);
const exe = process.env.HIL_CHROMIUM || "/usr/bin/chromium";

function fail(msg) {
  console.error("page_check: FAIL " + msg);
  process.exit(1);
}

(async () => {
  const userData = fs.mkdtempSync("/tmp/hil-page-check-");
  let ctx;
  try {
    ctx = await chromium.launchPersistentContext(userData, {
      executablePath: exe,
      headless: true,
      viewport: { width: 1400, height: 1500 },
      args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
        "--disable-component-update", "--disable-sync"],
    });
    const page = ctx.pages()[0] || (await ctx.newPage());
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    await page.goto(url, { waitUntil: "load", timeout: 20000 });
    await page.waitForFunction(() => Number(document.body.dataset.updates) >= 2 &&
      document.querySelectorAll("#topics-table tr").length > 5, null, { timeout: 20000 });
    const take = () => page.evaluate(() => ({
      updates: Number(document.body.dataset.updates),
      seq: document.body.dataset.seq,
      topics: document.querySelector("#topics-table").innerText,
      processes: document.querySelector("#processes-table").innerText,
      loop: document.querySelector("#loop-table").innerText,
      charts: Array.from(document.querySelectorAll(".chart")).map((c) => ({
        id: c.id, points: Number(c.dataset.points), canvas: c.querySelectorAll("canvas").length,
      })),
      chartsNote: !document.querySelector("#charts-note").hidden,
    }));
    const a = await take();
    await page.waitForTimeout(1500);
    await page.waitForFunction((n) => Number(document.body.dataset.updates) > n, a.updates, { timeout: 10000 });
    const b = await take();
    if (shot) await page.screenshot({ path: shot, fullPage: true });

    if (errors.length) fail("page errors: " + errors.join("; "));
    if (a.chartsNote) fail("the charting package is not served (charts note shown)");
    for (const t of ["sensor_frame", "plant_state", "force_demand", "valve_command", "gains", "health"]) {
      if (!b.topics.includes(t)) fail("topics table lacks " + t);
    }
    for (const p of ["plant", "ingest", "force_controller", "valve_controller", "tuner"]) {
      if (!b.processes.includes(p)) fail("processes table lacks " + p);
    }
    for (const id of ["chart-hist", "chart-latency", "chart-zs", "chart-force", "chart-isv", "chart-gains"]) {
      const c = b.charts.find((x) => x.id === id);
      if (!c) fail("no chart " + id);
      if (c.canvas < 1) fail(id + " has no canvas");
      if (!(c.points > 0)) fail(id + " has no data");
    }
    if (a.seq === b.seq) fail("snapshot number did not change: " + a.seq);
    if (a.topics === b.topics && a.loop === b.loop) fail("tables did not change between two snapshots");
    const za = a.charts.find((x) => x.id === "chart-latency").points;
    const zb = b.charts.find((x) => x.id === "chart-latency").points;
    if (!(zb > za)) fail(`latency-over-time chart did not grow (${za} -> ${zb})`);
    console.log(`page_check: ok (updates ${a.updates} -> ${b.updates}, snapshot ${a.seq} -> ${b.seq}, ` +
      `charts ${b.charts.map((c) => c.id + ":" + c.points).join(" ")})`);
    await ctx.close();
    process.exit(0);
  } catch (e) {
    if (ctx) await ctx.close().catch(() => {});
    fail(String(e && e.stack || e));
  } finally {
    fs.rmSync(userData, { recursive: true, force: true });
  }
})();
