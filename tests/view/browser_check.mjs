// The view in a real browser (tests/view/view_process_test.cpp runs this against a live slave and master):
// headless Debian chromium driven by playwright-core. Usage:
//   node browser_check.mjs URL SCREENSHOT.png [--no-webgl | --hud-shows=TEXT]
// --hud-shows waits (up to 15 s) until the measures panel says TEXT: a line that holds only in some states
// (the round trip, while the link is fresh) is waited for, not sampled once.
// Prints one JSON line of what it measured and exits 0, or prints why and exits 1. playwright-core is the
// page's dev dependency, installed in view/web/node_modules (FORCELINK_WEB names that folder).
// It waits for a number of updates, not a rate (a loaded host is slow, not wrong; a stopped feed still fails
// at the deadline): the rate is measured by the bench (bench/forcelink_cases.cpp view_load,
// docs/PERFORMANCE.md §10) and only reported here.
import { createRequire } from 'node:module';

const require = createRequire(`${process.env.FORCELINK_WEB}/package.json`);
const { chromium } = require('playwright-core');

const [url, screenshot, mode = ''] = process.argv.slice(2);
const noWebgl = mode === '--no-webgl';
const hudShows = mode.startsWith('--hud-shows=') ? mode.slice('--hud-shows='.length) : '';
const args = ['--no-sandbox', '--headless=new'];
args.push(...(noWebgl ? ['--disable-webgl', '--disable-3d-apis', '--disable-gpu']
                      : ['--use-angle=swiftshader', '--enable-unsafe-swiftshader']));
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args });
const failures = [];
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const consoleErrors = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  // Each state the page receives, in order, stamped with its own time: the master's t_s on the operator's
  // view, the slave's tick on an observer's.
  const stamps = [];
  page.on('websocket', (ws) => ws.on('framereceived', ({ payload }) => {
    const m = JSON.parse(payload.toString());
    if (m.type === 'state') stamps.push(m.master ? m.master.t_s : m.tick);
  }));
  await page.goto(url, { waitUntil: 'load' });
  if (noWebgl) {
    const message = await page.locator('#message').textContent({ timeout: 30000 });
    const visible = await page.locator('#message').isVisible();
    await page.screenshot({ path: screenshot });
    console.log(JSON.stringify({ message, visible }));
    if (!visible || !/WebGL/.test(message)) failures.push('no clear message without WebGL');
  } else {
    await page.waitForFunction(() => window.forcelinkView && window.forcelinkView.ready, null, { timeout: 30000 });
    const u0 = await page.evaluate(() => window.forcelinkView.updates);
    const first = await page.evaluate(() => window.forcelinkView.drawn());
    const t0 = Date.now();
    // At least 2 s (the slave must move in it) and at least kEnough updates, for up to 20 s.
    const kEnough = 30;
    await page.waitForTimeout(2000);
    await page.waitForFunction((n) => window.forcelinkView.updates >= n, u0 + kEnough, { timeout: 18000 })
      .catch(() => {});
    if (hudShows)
      await page.waitForFunction((t) => document.getElementById('measures').innerText.includes(t), hudShows,
                                 { timeout: 15000 }).catch(() => {});
    const seconds = (Date.now() - t0) / 1000;
    const result = await page.evaluate(() => {
      const v = window.forcelinkView;
      // Where the page drew the tip for the last state it received, against where that state's scene puts
      // it (the scene Foxglove draws too; its mapping from the slave's position is checked against closed
      // forms in tests/view/scene_test.cpp and, live, by foxglove_check.mjs).
      const drawn = v.drawn(), fed = v.last.tip;
      const scene = document.getElementById('scene');
      // Not blank: the WebGL canvas (drawing buffer preserved) has many distinct colours.
      const probe = document.createElement('canvas');
      probe.width = 160; probe.height = 100;
      const g = probe.getContext('2d');
      g.drawImage(scene, 0, 0, probe.width, probe.height);
      const px = g.getImageData(0, 0, probe.width, probe.height).data, colours = new Set();
      for (let i = 0; i < px.length; i += 4) colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
      return { updates: v.updates, drawn, fed, colours: colours.size, environment: v.welcome.environment,
               errors: v.errors, hud: document.getElementById('measures').innerText };
    });
    result.seconds = seconds;
    result.states_seen = stamps.length;
    result.rate_hz = Number(((result.updates - u0) / seconds).toFixed(1));
    result.first_drawn = first;
    result.console_errors = consoleErrors;
    await page.screenshot({ path: screenshot });
    console.log(JSON.stringify(result));
    if (consoleErrors.length) failures.push(`console errors: ${consoleErrors.join(' | ')}`);
    if (result.updates - u0 < kEnough)
      failures.push(`${result.updates - u0} updates in ${seconds.toFixed(1)} s, not ${kEnough}`);
    const stale = stamps.filter((t, i) => i > 0 && !(t > stamps[i - 1])).length;
    if (stamps.length < kEnough) failures.push(`only ${stamps.length} states seen on the page's WebSocket`);
    if (stale) failures.push(`${stale} of ${stamps.length} states not newer than the one before`);
    const off = Math.max(...result.drawn.map((d, i) => Math.abs(d - result.fed[i])));
    if (!(off < 1e-6)) failures.push(`drawn ${result.drawn} is not the fed ${result.fed}`);
    const moved = Math.max(...result.drawn.map((d, i) => Math.abs(d - first[i])));
    if (!(moved > 1e-4))
      failures.push(`the drawn slave did not move in ${seconds.toFixed(1)} s (${first} -> ${result.drawn})`);
    if (result.colours < 20) failures.push(`the canvas looks blank (${result.colours} colours)`);
  }
} finally {
  await browser.close();
}
if (failures.length) {
  console.log(`FAILED: ${failures.join('; ')}`);
  process.exit(1);
}
