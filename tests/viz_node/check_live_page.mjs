// The built-in live page in Debian's Chromium (driven by playwright-core): it loads from viz_node, its
// plots move (two screenshots a second apart differ, and so do the plot canvases), it names the active
// controller, and a click on a controller's button switches to it (the page shows it, and after the run
// the controller's summary does).
// Chromium starts while the run starts (it takes seconds on a loaded machine); the page is loaded once
// viz_node's log names its port.
// usage: node check_live_page.mjs <node_modules parent dir> <viz log> <run dir> <controller> <screenshot dir>
import { createRequire } from "node:module";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

const [jsDir, vizLog, runDir, target, shotDir] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(jsDir), "package.json"));
const { chromium } = require("playwright-core");
const fail = (m) => { console.error("FAIL: " + m); process.exit(1); };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
setTimeout(() => fail("timed out"), 240000).unref();

const profile = fs.mkdtempSync(path.join(os.tmpdir(), "viz-chromium-"));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1200, height: 620 },
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
try {
  const page = context.pages()[0] ?? (await context.newPage());
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  let url = null;
  while (!url) {
    const m = fs.existsSync(vizLog) && /serving ws:\/\/([^ ]+) /.exec(fs.readFileSync(vizLog, "utf8"));
    if (m) url = `http://${m[1]}/`;
    else await sleep(100);
  }
  await page.goto(url);
  await page.waitForFunction(() => document.getElementById("connection").textContent === "open", null, { timeout: 20000 });
  // The run moves: the step advances and the active controller is named.
  await page.waitForFunction(() => Number(document.getElementById("step").textContent) > 500, null, { timeout: 60000 });
  await page.waitForFunction(() => document.getElementById("active").textContent !== "?", null, { timeout: 20000 });
  const canvases = () => page.evaluate(() => [...document.querySelectorAll("canvas")].map((c) => c.toDataURL()));
  const stepA = Number(await page.textContent("#step"));
  const plotsA = await canvases();
  const shotA = await page.screenshot({ path: path.join(shotDir, "live_page_1.png") });
  await sleep(1000);
  const stepB = Number(await page.textContent("#step"));
  const plotsB = await canvases();
  const shotB = await page.screenshot({ path: path.join(shotDir, "live_page_2.png") });
  if ((await page.textContent("#connection")) !== "open") fail("the page lost its connection");
  if (!(stepB > stepA)) fail(`the step did not advance (${stepA} -> ${stepB})`);
  if (Buffer.compare(shotA, shotB) === 0) fail("the two screenshots are identical");
  const moved = plotsA.filter((p, i) => p !== plotsB[i]).length;
  if (moved < 3) fail(`only ${moved} of 4 plots changed in a second`);
  const before = await page.textContent("#active");
  await page.click(`#controllers button[data-controller="${target}"]`);
  try {
    await page.waitForFunction((t) => document.getElementById("active").textContent === t, target, { timeout: 30000 });
  } catch (e) {
    fail(`the page does not show '${target}' active; its log: ${await page.textContent("#log")}; ` +
         `connection ${await page.textContent("#connection")}; errors: ${errors.join("; ")}`);
  }
  await page.waitForFunction((t) => document.querySelector(`#controllers button.active`)?.dataset.controller === t,
                             target, { timeout: 10000 });
  const stepAtSwitch = Number(await page.textContent("#step"));
  await page.screenshot({ path: path.join(shotDir, "live_page_switched.png") });
  if (errors.length) fail("page errors: " + errors.join("; "));
  await context.close();
  while (!fs.existsSync(path.join(runDir, "summary.json"))) await sleep(200);
  const summary = JSON.parse(fs.readFileSync(path.join(runDir, "controller_summary.json"), "utf8"));
  if (summary.active !== target || summary.switch_count < 1) fail(`controller summary: active ${summary.active}`);
  console.log(`OK: page loaded from ${url}, step ${stepA} -> ${stepB} in 1 s, ${moved} of 4 plots moved, ` +
              `the click switched '${before}' -> '${summary.active}' (page showed it at step ${stepAtSwitch}; ` +
              `${summary.switch_count} switch(es) in the summary); ` +
              `screenshots in ${shotDir}`);
} finally {
  await context.close().catch(() => {});
  fs.rmSync(profile, { recursive: true, force: true });
}
process.exit(0);
