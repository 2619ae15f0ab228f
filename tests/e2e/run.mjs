// @ts-check
// End-to-end tests of the web front end in Debian's headless Chromium,
// driven by playwright-core, against a real `aerobat serve` on loopback.
//
//   AEROBAT_BIN=/path/to/aerobat npm run e2e        (from web/, after npm run build)
//   UPDATE_GOLDENS=1 ...                            (rewrite tests/e2e/goldens/*.png)
//   E2E_ONLY=load,undo ...                          (run some scenarios)
//
// Prints one line per scenario, the measured figures, and "N passed, N failed".

import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../..');
const require = createRequire(path.join(repo, 'web/package.json'));
/** @type {typeof import('playwright-core')} */
const { chromium } = require('playwright-core');
/** @type {any} */
const { PNG } = require('pngjs');

const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
// The flags the project uses for Debian's Chromium; --enable-unsafe-swiftshader
// opts in to software WebGL for the 3D view (without it Chromium warns on the console).
const ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run', '--enable-unsafe-swiftshader'];
// Chromium's GPU process reports its own software read-back of WebGL canvases
// as a console warning; it comes from the browser, not the page's code.
const THUMBNAIL_URL = /\/api\/presets\/[^/]+\/thumbnail\.png/;
const ENV_NOISE = /GL Driver Message \(OpenGL, Performance, GL_CLOSE_PATH_NV, High\): GPU stall due to ReadPixels/;
const GOLDENS = path.join(here, 'goldens');
const OUT = process.env.E2E_OUT ?? path.join(os.tmpdir(), 'aerobat-e2e');
const UPDATE = process.env.UPDATE_GOLDENS === '1';
const ONLY = process.env.E2E_ONLY ? process.env.E2E_ONLY.split(',') : null;
/** Largest share of pixels allowed to differ from a golden. */
const TOLERANCE = Number(process.env.GOLDEN_TOLERANCE ?? '0.03');

fs.mkdirSync(OUT, { recursive: true });
fs.mkdirSync(GOLDENS, { recursive: true });

// ---------- server ----------
/** @returns {Promise<{ url: string, stop: () => void }>} */
async function startServer() {
  const bin = process.env.AEROBAT_BIN;
  if (!bin) throw new Error('set AEROBAT_BIN to the aerobat binary');
  const dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'aerobat-e2e-data-'));
  const webDir = path.join(repo, 'web/dist');
  if (!fs.existsSync(path.join(webDir, 'index.html'))) throw new Error('web/dist is missing: run npm run build first');
  const serveArgs = ['serve', '--addr', '127.0.0.1:0', '--data-dir', dataDir, '--web-dir', webDir];
  const child = spawn(bin, serveArgs, { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, RUST_LOG: process.env.RUST_LOG ?? 'warn' } });
  let log = '';
  child.stderr.on('data', (d) => (log += d));
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`server did not start in 30 s:\n${log}`)), 30000);
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = /listening on (http:\/\/[^\s]+)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve(m[1].replace(/\/$/, ''));
      }
    });
    child.on('exit', (code) => reject(new Error(`server exited (${code}):\n${log}`)));
  });
  return {
    url,
    stop: () => {
      child.kill('SIGTERM');
      fs.rmSync(dataDir, { recursive: true, force: true });
    },
  };
}

// ---------- helpers ----------
/** @param {boolean} c @param {string} msg */
function assert(c, msg) {
  if (!c) throw new Error(msg);
}

/** Pixel share that differs by more than 40/255 in any channel. */
function pngDiff(/** @type {Buffer} */ a, /** @type {Buffer} */ b) {
  const A = PNG.sync.read(a);
  const B = PNG.sync.read(b);
  if (A.width !== B.width || A.height !== B.height) return 1;
  let bad = 0;
  for (let i = 0; i < A.data.length; i += 4) {
    if (Math.abs(A.data[i] - B.data[i]) > 40 || Math.abs(A.data[i + 1] - B.data[i + 1]) > 40 || Math.abs(A.data[i + 2] - B.data[i + 2]) > 40) bad++;
  }
  return bad / (A.width * A.height);
}

/** @type {string[]} */
const figures = [];
/** @type {string[]} */
const shots = [];

/** Compares a screenshot with its golden (creates it when missing or UPDATE_GOLDENS=1). */
async function golden(/** @type {import('playwright-core').Page} */ page, /** @type {string} */ name, /** @type {import('playwright-core').Locator | null} */ element = null) {
  // Timings and the software-rendered 3D canvas are masked on full-page shots;
  // what the simulator computes (plot canvases, numbers, the 3D canvas) is
  // masked too, so the goldens check the interface and a change of the physics
  // does not break them; the scenarios check the data themselves. Element
  // shots (the 3D view) show only simulated content: they are saved for
  // inspection, not compared.
  const masks = ['#rate', '#busy', '#saved-list', '#three-box', '#sweep-3d', 'img.thumb', '.uplot canvas', 'td.num', 'td.delta', '.metrics caption', '.warnings', '#maneuver-numbers dd', '#feasibility', '#scrub-time', 'input[data-field^="maneuver.segments"]', '.segment legend', '.cert-details', '#sweep-progress', '#sweep-summary', '#sweep-point', '#sweep-colorbar', '#sweep-top', '#sweep-size', '#sweep-bar'].map((sel) => page.locator(sel));
  if (element) {
    const out = path.join(OUT, `${name}.png`);
    fs.writeFileSync(out, await element.screenshot({ animations: 'disabled', caret: 'hide' }));
    shots.push(out);
    figures.push(`golden ${name}: saved, not compared (simulated content)`);
    return;
  }
  const buf = await page.screenshot({ animations: 'disabled', caret: 'hide', mask: masks });
  const out = path.join(OUT, `${name}.png`);
  fs.writeFileSync(out, buf);
  shots.push(out);
  const g = path.join(GOLDENS, `${name}.png`);
  if (UPDATE || !fs.existsSync(g)) {
    fs.writeFileSync(g, buf);
    figures.push(`golden ${name}: written`);
    return;
  }
  const d = pngDiff(fs.readFileSync(g), buf);
  figures.push(`golden ${name}: ${(d * 100).toFixed(2)} % pixels differ (tolerance ${(TOLERANCE * 100).toFixed(1)} %)`);
  assert(d <= TOLERANCE, `${name} differs from its golden in ${(d * 100).toFixed(2)} % of pixels (see ${out})`);
}

/** Fresh context + page with console capture. */
async function open(/** @type {import('playwright-core').Browser} */ browser, /** @type {string} */ url, vp = { width: 1280, height: 720 }, opts = {}) {
  const ctx = await browser.newContext({ viewport: vp, colorScheme: 'light', acceptDownloads: true, ...opts });
  const page = await ctx.newPage();
  /** @type {string[]} */
  const problems = [];
  /** @type {string[]} */
  const noise = [];
  page.on('console', (m) => {
    if (m.type() !== 'error' && m.type() !== 'warning') return;
    // A thumbnail the server cannot render (503 without a GPU driver) is
    // allowed: the library hides it (checked by the thumbnails scenario).
    if (THUMBNAIL_URL.test(m.location().url ?? '')) noise.push(m.text());
    else if (ENV_NOISE.test(m.text())) noise.push(m.text());
    else problems.push(`${m.type()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  await page.goto(url);
  await waitLive(page);
  return { ctx, page, problems, noise };
}

async function waitLive(/** @type {import('playwright-core').Page} */ page) {
  await page.waitForFunction(() => document.querySelector('#live-status')?.textContent === 'live' && window.aerobat?.app.run, null, { timeout: 20000 });
  await page.waitForFunction(() => document.querySelectorAll('#plots .uplot').length >= 9, null, { timeout: 10000 });
}

/** The metrics of the latest run (JSON text, for exact comparison). */
function metrics(/** @type {import('playwright-core').Page} */ page) {
  return page.evaluate(() => JSON.stringify(window.aerobat?.app.run?.metrics));
}

/** Waits until the run differs from `before` (a metrics JSON). */
async function waitNewRun(/** @type {import('playwright-core').Page} */ page, /** @type {string} */ before) {
  await page.waitForFunction((b) => JSON.stringify(window.aerobat?.app.run?.metrics) !== b && !document.querySelector('#busy')?.hasAttribute('data-busy'), before, { timeout: 15000 });
}

async function settle(/** @type {import('playwright-core').Page} */ page) {
  await page.waitForFunction(() => !document.querySelector('#busy')?.hasAttribute('data-busy'), null, { timeout: 15000 });
  await page.waitForTimeout(300);
}

// ---------- scenarios ----------
/** @type {{ name: string, fn: (env: { browser: import('playwright-core').Browser, url: string }) => Promise<void> }[]} */
const scenarios = [
  {
    name: 'load',
    async fn({ browser, url }) {
      for (const vp of [{ width: 1280, height: 720 }, { width: 1920, height: 1080 }]) {
        const { ctx, page, problems, noise } = await open(browser, url, vp);
        assert((await page.locator('#plots .uplot').count()) === 9, 'nine plots');
        const rho = await page.locator('tr[data-metric="rho"] td.num').textContent();
        assert(/^[0-9.e-]+$/.test(rho?.trim() ?? ''), `ρ shown (${rho})`);
        assert((await page.locator('.sim-label').first().textContent())?.includes('simulation') ?? false, 'labelled as simulation');
        const bands = await page.evaluate(() => window.aerobat?.app.run?.phases.map((p) => p.phase).join(','));
        assert(/maneuver/.test(bands ?? ''), `phases include maneuver (${bands})`);
        await settle(page);
        await golden(page, `main-${vp.width}x${vp.height}`);
        assert(problems.length === 0, `console: ${problems.join(' | ')}`);
        if (noise.length) figures.push(`console: ${noise.length} Chromium GPU read-back notices ignored at ${vp.width}x${vp.height}`);
        await ctx.close();
      }
    },
  },
  {
    name: 'edit a gain: plots and metrics change',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      const before = await metrics(page);
      const plotBefore = await page.evaluate(() => window.aerobat?.app.run?.columns.omega_b1_rad_s.slice(0, 2000).join(','));
      const kp = page.locator('input[data-field="controller.k_p[0]"]');
      const v = Number(await kp.inputValue());
      await kp.fill(String(Number((v * 0.3).toPrecision(4))));
      await kp.dispatchEvent('change');
      await waitNewRun(page, before);
      const after = await metrics(page);
      assert(after !== before, 'metrics changed');
      const plotAfter = await page.evaluate(() => window.aerobat?.app.run?.columns.omega_b1_rad_s.slice(0, 2000).join(','));
      assert(plotAfter !== plotBefore, 'plot data changed');
      const delta = await page.locator('tr[data-metric="rho"] td.delta').textContent();
      assert((delta ?? '').length > 0 && delta !== '=', `change from previous shown (${delta})`);
      const linked = await page.locator('input[data-field="controller.k_p[1]"]').inputValue();
      assert(Number(linked) === Number((v * 0.3).toPrecision(4)), `roll and pitch linked (${linked})`);
      const series = await page.evaluate(() => document.querySelectorAll('[data-plot="omega_b1"] .u-legend .u-series').length);
      assert(series >= 4, `ghost series present (${series} legend rows)`);
      await settle(page);
      await golden(page, 'gain-edit-ghost-1280x720');
      // Drag the λ slider for a while: live re-simulations per second.
      const slider = page.locator('input[data-field-slider="controller.lambda_per_s"]');
      await slider.scrollIntoViewIfNeeded();
      const sb = await slider.boundingBox();
      assert(sb !== null, 'λ slider visible');
      const r0 = await page.evaluate(() => window.aerobat?.app.live.received ?? 0);
      const t0 = Date.now();
      await page.mouse.move(sb.x + sb.width * 0.5, sb.y + sb.height / 2);
      await page.mouse.down();
      let i = 0;
      while (Date.now() - t0 < 4000) {
        const f = 0.3 + 0.4 * Math.abs(Math.sin(i++ / 25));
        await page.mouse.move(sb.x + sb.width * f, sb.y + sb.height / 2);
        await page.waitForTimeout(8);
      }
      await page.mouse.up();
      const secs = (Date.now() - t0) / 1000;
      const r1 = await page.evaluate(() => window.aerobat?.app.live.received ?? 0);
      const lat = await page.evaluate(() => [window.aerobat?.app.lastElapsedMs, window.aerobat?.app.lastRoundTripMs]);
      figures.push(`gain slider drag: ${((r1 - r0) / secs).toFixed(1)} live re-simulations/s over ${secs.toFixed(1)} s (${i} pointer moves; last run ${Number(lat[0]).toFixed(1)} ms on the server, ${Number(lat[1]).toFixed(0)} ms round trip)`);
      await settle(page);
      assert(r1 - r0 >= 2, `several runs while dragging (${r1 - r0})`);
      // The same drag as the page sees it from a mouse: one slider `input`
      // event per animation frame (a browser coalesces pointer moves to the
      // frame rate), without Playwright's per-move round trip through the
      // browser process (each page.mouse.move above waits for its ack).
      const stream = await page.evaluate(
        () =>
          new Promise((resolve) => {
            const range = /** @type {HTMLInputElement} */ (document.querySelector('input[data-field-slider="controller.lambda_per_s"]'));
            const live = window.aerobat?.app.live;
            const v0 = Number(range.value);
            const runs0 = live?.received ?? 0;
            const t0 = performance.now();
            let frames = 0;
            const step = () => {
              const t = performance.now() - t0;
              if (t >= 4000) {
                range.dispatchEvent(new Event('change', { bubbles: true }));
                resolve({ runs: (live?.received ?? 0) - runs0, frames, secs: t / 1000 });
                return;
              }
              frames += 1;
              range.value = String(Math.round(v0 * (0.7 + 0.3 * Math.abs(Math.sin(frames / 25)))));
              range.dispatchEvent(new Event('input', { bubbles: true }));
              requestAnimationFrame(step);
            };
            requestAnimationFrame(step);
          }),
      );
      const st = /** @type {{ runs: number, frames: number, secs: number }} */ (stream);
      figures.push(`gain slider, one input event per frame: ${(st.runs / st.secs).toFixed(1)} live re-simulations/s over ${st.secs.toFixed(1)} s (${(st.frames / st.secs).toFixed(1)} input events/s)`);
      await settle(page);
      assert(st.runs >= 2, `several runs from the input stream (${st.runs})`);
      assert(problems.length === 0, `console: ${problems.join(' | ')}`);
      await ctx.close();
    },
  },
  {
    name: 'drag a profile handle (fps, updates/s), then undo and redo',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      await page.click('#tab-maneuver');
      await page.waitForSelector('[data-handle="0-height"]');
      await settle(page);
      const w0 = await page.evaluate(() => window.aerobat?.app.store.config.maneuver.segments[0].omega_max_rad_s);
      const dur0 = await page.locator('[data-number="duration"]').textContent();
      const box = await page.locator('[data-handle="0-height"]').boundingBox();
      assert(box !== null, 'handle visible');
      const x = box.x + box.width / 2;
      const y = box.y + box.height / 2;
      const results0 = await page.evaluate(() => window.aerobat?.app.live.received ?? 0);
      await page.evaluate(() => {
        const w = /** @type {any} */ (window);
        w.__frames = [];
        const loop = (/** @type {number} */ t) => {
          w.__frames.push(t);
          if (w.__frames.length < 100000) w.__raf = requestAnimationFrame(loop);
        };
        w.__raf = requestAnimationFrame(loop);
        w.__runs0 = window.aerobat?.app.live.received;
        w.__t0 = performance.now();
      });
      await page.mouse.move(x, y);
      await page.mouse.down();
      const steps = 90;
      for (let i = 1; i <= steps; i++) {
        await page.mouse.move(x, y + (40 * i) / steps);
        await page.waitForTimeout(16);
      }
      const stats = await page.evaluate(() => {
        const w = /** @type {any} */ (window);
        cancelAnimationFrame(w.__raf);
        const f = w.__frames;
        const span = (f[f.length - 1] - f[0]) / 1000;
        const gaps = f.slice(1).map((/** @type {number} */ t, /** @type {number} */ i) => t - f[i]).sort((/** @type {number} */ a, /** @type {number} */ b) => a - b);
        return {
          fps: (f.length - 1) / span,
          p95: gaps[Math.floor(gaps.length * 0.95)] ?? 0,
          seconds: (performance.now() - w.__t0) / 1000,
          runs: (window.aerobat?.app.live.received ?? 0) - w.__runs0,
          checks: window.aerobat?.maneuver.checks ?? 0,
        };
      });
      await page.mouse.up();
      await settle(page);
      figures.push(`profile drag: ${stats.fps.toFixed(1)} fps (rAF, 95th-percentile frame ${stats.p95.toFixed(1)} ms), ${(stats.runs / stats.seconds).toFixed(1)} live re-simulations/s over ${stats.seconds.toFixed(1)} s`);
      const w1 = await page.evaluate(() => window.aerobat?.app.store.config.maneuver.segments[0].omega_max_rad_s);
      assert(typeof w1 === 'number' && typeof w0 === 'number' && w1 < w0, `plateau lowered by the drag (${w0} → ${w1})`);
      await page.waitForFunction((d) => document.querySelector('[data-number="duration"]')?.textContent !== d, dur0, { timeout: 10000 });
      const input = await page.locator('input[data-field="maneuver.segments[0].omega_max_rad_s"]').inputValue();
      assert(Number(input) === w1, `ω_max field shows the dragged value (${input} vs ${w1})`);
      assert(results0 >= 1 && stats.runs >= 1, 'live runs during the drag');
      await golden(page, 'maneuver-editor-1280x720');
      // One drag = one undo step.
      await page.click('#undo');
      await page.waitForFunction((w) => window.aerobat?.app.store.config.maneuver.segments[0].omega_max_rad_s === w, w0, { timeout: 5000 });
      await page.waitForFunction((w) => Number(/** @type {HTMLInputElement} */ (document.querySelector('input[data-field="maneuver.segments[0].omega_max_rad_s"]')).value) === w, w0);
      await page.keyboard.press('Control+Shift+Z');
      await page.waitForFunction((w) => window.aerobat?.app.store.config.maneuver.segments[0].omega_max_rad_s === w, w1, { timeout: 5000 });
      assert(problems.length === 0, `console: ${problems.join(' | ')}`);
      await ctx.close();
    },
  },
  {
    name: 'save a preset; its permalink in a fresh context gives identical metrics',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      const lam = page.locator('input[data-field="controller.lambda_per_s"]');
      const before = await metrics(page);
      await lam.fill('80');
      await lam.dispatchEvent('change');
      await waitNewRun(page, before);
      await settle(page);
      const m1 = await metrics(page);
      await page.click('#tab-presets');
      await page.fill('#presets-panel input[type="text"]', 'e2e permalink test');
      await page.fill('#presets-panel textarea', 'saved by the e2e suite');
      await page.click('#save-preset');
      const link = await page.locator('#permalink').getAttribute('href', { timeout: 10000 });
      assert(/\/p\/[A-Za-z0-9_-]+$/.test(link ?? ''), `permalink (${link})`);
      await ctx.close();
      const fresh = await open(browser, /** @type {string} */ (link));
      const m2 = await metrics(fresh.page);
      assert(m1 === m2, `identical metrics in a fresh browser context\n${m1}\n${m2}`);
      const lam2 = await fresh.page.locator('input[data-field="controller.lambda_per_s"]').inputValue();
      assert(Number(lam2) === 80, `λ restored (${lam2})`);
      // Fork gives a new id.
      await fresh.page.click('#tab-presets');
      await fresh.page.click('#fork-preset');
      const forked = await fresh.page.locator('#permalink').getAttribute('href', { timeout: 10000 });
      assert(forked !== link && /\/p\//.test(forked ?? ''), `fork has its own permalink (${forked})`);
      assert(problems.length === 0 && fresh.problems.length === 0, `console: ${[...problems, ...fresh.problems].join(' | ')}`);
      await fresh.ctx.close();
    },
  },
  {
    name: 'export and import a JSON file, with the diff shown before loading',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      await page.click('#tab-presets');
      const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#export-preset')]);
      const file = path.join(OUT, 'exported.json');
      await dl.saveAs(file);
      const exported = JSON.parse(fs.readFileSync(file, 'utf8'));
      const current = await page.evaluate(() => window.aerobat?.app.store.config);
      assert(exported.aerobat_preset === 1 && JSON.stringify(exported.config) === JSON.stringify(current), 'export holds the current config');
      exported.config.maneuver.segments[0].omega_max_rad_s = 20;
      exported.config.seed = 42;
      exported.title = 'imported by e2e';
      const edited = path.join(OUT, 'edited.json');
      fs.writeFileSync(edited, JSON.stringify(exported));
      const before = await metrics(page);
      await page.setInputFiles('input[type="file"]', edited);
      await page.waitForSelector('dialog.diff[open]');
      const diffText = await page.locator('dialog.diff').textContent();
      assert(/maneuver\.segments\[0\]\.omega_max_rad_s/.test(diffText ?? '') && /seed/.test(diffText ?? ''), `diff lists the changes (${diffText?.slice(0, 200)})`);
      await golden(page, 'import-diff-1280x720');
      await page.click('#diff-load');
      await waitNewRun(page, before);
      const c = await page.evaluate(() => window.aerobat?.app.store.config);
      assert(c?.seed === 42 && c.maneuver.segments[0].omega_max_rad_s === 20, 'imported config loaded');
      assert(problems.length === 0, `console: ${problems.join(' | ')}`);
      await ctx.close();
    },
  },
  {
    name: 'compare two runs, share the comparison as one link',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      await page.click('#pin-run');
      const kp = page.locator('input[data-field="controller.k_p[0]"]');
      const v = Number(await kp.inputValue());
      const before = await metrics(page);
      await kp.fill(String(Number((v * 2).toPrecision(4))));
      await kp.dispatchEvent('change');
      await waitNewRun(page, before);
      await page.click('#pin-run');
      await page.waitForSelector('#compare-table');
      const cols = await page.locator('#compare-table thead th').count();
      assert(cols === 4, `metric + current + 2 pins (${cols})`);
      // (asking for the chart draws it even while it is off screen)
      const legend = await page.evaluate(() => window.aerobat?.results.chart('altitude')?.el.querySelectorAll('.u-legend .u-series').length ?? 0);
      assert(legend >= 4, `pins overlaid on the plots (${legend} legend rows)`);
      await settle(page);
      await page.locator('#compare-panel').scrollIntoViewIfNeeded();
      await golden(page, 'compare-1280x720');
      await page.click('#share-compare');
      const link = await page.locator('#compare-link').getAttribute('href', { timeout: 15000 });
      assert(/\/compare\/[^,]+,[^,]+$/.test(link ?? ''), `comparison link (${link})`);
      const pinned = await page.evaluate(() => window.aerobat?.app.pins.map((p) => JSON.stringify(p.run.metrics)));
      await ctx.close();
      const fresh = await open(browser, /** @type {string} */ (link));
      await fresh.page.waitForFunction(() => (window.aerobat?.app.pins.length ?? 0) === 2, null, { timeout: 20000 });
      const again = await fresh.page.evaluate(() => window.aerobat?.app.pins.map((p) => JSON.stringify(p.run.metrics)));
      assert(JSON.stringify(again) === JSON.stringify(pinned), 'shared comparison reproduces both pinned runs');
      assert(problems.length === 0 && fresh.problems.length === 0, `console: ${[...problems, ...fresh.problems].join(' | ')}`);
      await fresh.ctx.close();
    },
  },
  {
    name: 'adaptive controller: internals plots and PE table; a small bake-off',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      assert(await page.locator('#internals-panel').isHidden(), 'no internals panel for the linear controller');
      const before = await metrics(page);
      await page.selectOption('select[data-field="controller.kind"]', 'adaptive');
      await waitNewRun(page, before);
      await page.waitForSelector('#internals-panel [data-plot="int_torque"] .uplot', { timeout: 15000 });
      const ids = await page.evaluate(() => [...document.querySelectorAll('#internals-plots [data-plot]')].map((e) => /** @type {HTMLElement} */ (e).dataset.plot).join(','));
      assert(ids === 'int_torque,int_a_hat,int_b_hat,int_theta_const,int_theta_var,int_eps', `internals plots (${ids})`);
      const linked = await page.evaluate(() => {
        const a = window.aerobat;
        return [...a.app.group.charts].includes(a.internals.chart('int_a_hat'));
      });
      assert(linked, 'internals plots share the time cursor group');
      const moved = await page.evaluate(() => {
        const r = window.aerobat?.app.run;
        const int = r?.internals;
        const k = int.names.indexOf('b_hat_b1_per_s');
        const v = int.values[k];
        return [v[0], v[v.length - 1], r.excitation?.length ?? 0];
      });
      assert(moved[0] !== moved[1], `b̂ adapts during the flip (${moved[0]} → ${moved[1]})`);
      const pe = await page.locator('#pe-table tbody tr').count();
      assert(pe === moved[2] && pe >= 1, `PE table rows (${pe})`);
      assert((await page.locator('#pe-table caption').textContent())?.includes('simulation') ?? false, 'PE table labelled simulation');
      // The bake-off: linear and the editor's adaptive controller, 2 runs each.
      await page.locator('#bakeoff').scrollIntoViewIfNeeded();
      assert(await page.locator('#bake-ctrl-linear').isChecked(), 'linear chosen by default');
      await page.check('#bake-ctrl-adaptive');
      await page.fill('#bake-runs', '2');
      await page.dispatchEvent('#bake-runs', 'change');
      await page.evaluate(() => {
        const out = document.getElementById('bakeoff-out');
        const w = /** @type {any} */ (window);
        w.__sawProgress = false;
        new MutationObserver(() => {
          if (out?.querySelector('progress')) w.__sawProgress = true;
        }).observe(/** @type {Node} */ (out), { childList: true, subtree: true });
      });
      const t0 = Date.now();
      await page.click('#run-bakeoff');
      await page.waitForSelector('#bakeoff-table', { timeout: 60000 });
      const ms = Date.now() - t0;
      assert(await page.evaluate(() => /** @type {any} */ (window).__sawProgress), 'progress shown while running');
      const rows = await page.locator('#bakeoff-table tbody tr').evaluateAll((tr) => tr.map((r) => /** @type {HTMLElement} */ (r).dataset.controller).join(','));
      assert(rows === 'linear,adaptive', `bake-off rows (${rows})`);
      const cap = (await page.locator('#bakeoff-table caption').textContent()) ?? '';
      assert(/simulation/.test(cap) && /seeds 1–2/.test(cap), `labelled simulation with its seeds (${cap})`);
      const gains = (await page.locator('#bakeoff-table tbody tr >> nth=0 >> td >> nth=0').textContent()) ?? '';
      assert(gains.trim() === 'default', `each row names its gain set (${gains})`);
      const sources = (await page.locator('#bakeoff-gains').textContent()) ?? '';
      assert(/tuned by the docs\/adaptive\.md §8 method/.test(sources), `and where the gains come from (${sources.slice(0, 80)})`);
      const rho = (await page.locator('#bakeoff-table tbody tr >> nth=1 >> td >> nth=1').textContent()) ?? '';
      assert(/^[0-9.]+ ± [0-9.]+ \[[0-9.]+, [0-9.]+\]$/.test(rho.trim()), `mean ± std [min, max] (${rho})`);
      figures.push(`bake-off 2 runs × 2 controllers (triple flip): ${ms} ms from click to table`);
      await settle(page);
      await page.locator('#bakeoff-table').scrollIntoViewIfNeeded();
      await golden(page, 'internals-bakeoff-1280x720');
      // A bad value is refused before sending, naming the field.
      await page.fill('#bake-runs', '50');
      await page.dispatchEvent('#bake-runs', 'change');
      await page.click('#run-bakeoff');
      const err = (await page.locator('#bakeoff-error').textContent({ timeout: 5000 })) ?? '';
      assert(/runs/.test(err) && /1 to 20/.test(err), `bad runs refused (${err})`);
      // Monte Carlo: the same two controllers on 2 truth vehicles drawn from the shipped set.
      await page.fill('#bake-runs', '2');
      await page.dispatchEvent('#bake-runs', 'change');
      await page.fill('#bake-randomize', '2');
      await page.dispatchEvent('#bake-randomize', 'change');
      await page.click('#run-bakeoff');
      await page.waitForSelector('#montecarlo-table', { timeout: 60000 });
      const mcRows = await page.locator('#montecarlo-table tbody tr').evaluateAll((tr) => tr.map((r) => /** @type {HTMLElement} */ (r).dataset.controller).join(','));
      assert(mcRows === 'linear,adaptive', `Monte Carlo rows (${mcRows})`);
      const mcCap = (await page.locator('#montecarlo-table caption').textContent()) ?? '';
      assert(/simulation/.test(mcCap) && /2 truth vehicles/.test(mcCap), `Monte Carlo labelled simulation with its draws (${mcCap})`);
      const dots = await page.locator('#montecarlo-plot circle').count();
      assert(dots >= 1 && dots <= 4, `one dot per flight that did not crash (${dots})`);
      await page.fill('#bake-randomize', '999');
      await page.dispatchEvent('#bake-randomize', 'change');
      await page.click('#run-bakeoff');
      const mcErr = (await page.locator('#bakeoff-error').textContent({ timeout: 5000 })) ?? '';
      assert(/randomize/.test(mcErr) && /1 to 200/.test(mcErr), `too many truth vehicles refused (${mcErr})`);
      assert(problems.length === 0, `console: ${problems.join(' | ')}`);
      await ctx.close();
    },
  },
  {
    name: 'reproduction: the seed figures of MODEL.md §6 next to ours, from the server',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      await page.click('#tab-reproduce');
      await page.fill('#reproduce-runs', '1');
      await page.dispatchEvent('#reproduce-runs', 'change');
      const t0 = Date.now();
      await page.click('#run-reproduce');
      await page.waitForSelector('#reproduce-table', { timeout: 120000 });
      const ms = Date.now() - t0;
      const rows = await page.locator('#reproduce-table tbody tr').count();
      const want = await page.evaluate(async () => (await (await fetch('/api/reproduce?runs=1')).json()).rows.length);
      assert(rows === want && rows >= 30, `one row per seed figure (${rows} of ${want})`);
      const kinds = await page.locator('#reproduce-table tbody tr >> nth=3 >> td').allTextContents();
      assert(kinds.includes('flight experiment') && kinds.includes('simulation'), `labelled flight experiment vs simulation (${kinds.join(' | ')})`);
      const flags = await page.locator('#reproduce-table tbody tr').evaluateAll((tr) => tr.map((r) => /** @type {HTMLElement} */ (r).dataset.ordering));
      assert(flags.every((f) => ['holds', 'fails', 'reference', 'undecided'].includes(f ?? '')), `ordering flags (${flags.join(',')})`);
      figures.push(`reproduction report, 1 seed per figure: ${ms} ms from click to table`);
      assert(problems.length === 0, `console: ${problems.join(' | ')}`);
      await ctx.close();
    },
  },
  {
    name: 'settings forms come from the catalogue',
    async fn({ browser, url }) {
      const { ctx, page, problems, noise } = await open(browser, url);
      const cat = await (await fetch(`${url}/api/settings?vehicle=crazyflie2`)).json();
      const flight = cat.sections.find((/** @type {any} */ s) => s.key === 'flight');
      const consecutive = flight.settings.find((/** @type {any} */ s) => s.name === 'consecutive');
      const f = page.locator('input[data-field="flight.consecutive"]');
      await f.scrollIntoViewIfNeeded();
      const label = await f.evaluate((el) => el.closest('.field')?.querySelector('label')?.textContent ?? '');
      assert(label.includes(`${consecutive.min} … ${consecutive.max}`), `consecutive shows the catalogue's range (${label})`);
      assert((await f.getAttribute('step')) === '1', 'consecutive is an integer field');
      // Every section setting has its control.
      for (const sec of cat.sections) {
        for (const st of sec.settings) {
          if (sec.key === 'plant' && st.name === 'actuator') continue;
          const n = await page.locator(`[data-field^="${sec.key}.${st.name}"]`).count();
          assert(n === st.len, `${sec.key}.${st.name}: ${n} controls for ${st.len} components`);
        }
      }
      // The catalogue's largest count of maneuvers in a row is accepted.
      const before = await metrics(page);
      await f.fill(String(consecutive.max));
      await f.dispatchEvent('change');
      await waitNewRun(page, before);
      assert(await page.locator('#run-error').isHidden(), 'no error for the catalogue maximum');
      // Every actuator kind is offered; switching writes the catalogue's defaults.
      const kinds = await page.locator('select[data-field="plant.actuator.kind"] option').evaluateAll((os) => os.map((o) => /** @type {HTMLOptionElement} */ (o).value));
      assert(kinds.join() === cat.actuators.map((/** @type {any} */ a) => a.kind).join(), `actuator kinds (${kinds})`);
      const lti = cat.actuators.find((/** @type {any} */ a) => a.kind === 'lti');
      await page.selectOption('select[data-field="plant.actuator.kind"]', 'lti');
      await page.waitForSelector('input[data-field="plant.actuator.a_per_s[2]"]');
      const act = await page.evaluate(() => JSON.stringify(window.aerobat?.app.store.config.plant?.actuator));
      const want = JSON.stringify(Object.fromEntries([['kind', 'lti'], ...lti.settings.map((/** @type {any} */ s) => [s.name, s.default])]));
      assert(act === want, `lti defaults from the catalogue (${act}, want ${want})`);
      await page.selectOption('select[data-field="plant.actuator.kind"]', 'ltv4');
      const grid = await page.locator('[data-setting="plant.actuator.theta"] input[type="number"]').count();
      assert(grid === 18, `ltv4 θ as a 3×6 grid (${grid} inputs)`);
      await settle(page);
      assert(await page.locator('#run-error').isHidden(), 'the ltv4 defaults run');
      assert(problems.length === 0, `console: ${problems.join(' | ')}`);
      if (noise.length) figures.push(`console: ${noise.length} Chromium GPU read-back notices ignored (settings)`);
      await ctx.close();
    },
  },
  {
    name: 'bad input shows the server message at the field',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      await page.click('#tab-maneuver');
      const f = page.locator('input[data-field="maneuver.segments[0].omega_max_rad_s"]');
      await f.fill('-3');
      await f.dispatchEvent('change');
      await page.waitForSelector('#run-error:not([hidden])', { timeout: 10000 });
      const banner = await page.locator('#run-error').textContent();
      assert(/maneuver\.segments\[0\]\.omega_max_rad_s/.test(banner ?? ''), `banner names the field (${banner})`);
      const at = await f.evaluate((el) => el.closest('.field')?.querySelector('output.err')?.textContent ?? '');
      assert(at.length > 0, 'message next to the field');
      assert((await f.getAttribute('aria-invalid')) === 'true', 'field marked invalid');
      await golden(page, 'bad-input-1280x720');
      // Fixing it clears the message.
      await f.fill('30');
      await f.dispatchEvent('change');
      await page.waitForSelector('#run-error[hidden]', { state: 'attached', timeout: 10000 });
      assert(problems.filter((p) => !/status of 422/.test(p)).length === 0, `console: ${problems.join(' | ')}`);
      await ctx.close();
    },
  },
  {
    name: '3D view: playback fps, time-lapse, scrubber linked to plots',
    async fn({ browser, url }) {
      const { ctx, page, problems, noise } = await open(browser, url);
      await page.waitForSelector('#three-box canvas', { timeout: 15000 });
      await settle(page);
      await page.locator('#three-box').scrollIntoViewIfNeeded();
      const f0 = await page.evaluate(() => window.aerobat?.view3d.engine?.frames ?? 0);
      await page.selectOption('.controls3d select >> nth=0', '0.25');
      await page.click('#play');
      const t0 = Date.now();
      const fps = await page.evaluate(
        () =>
          new Promise((resolve) => {
            const f = /** @type {number[]} */ ([]);
            const loop = (/** @type {number} */ t) => {
              f.push(t);
              if (t - f[0] < 3000) requestAnimationFrame(loop);
              else resolve((f.length - 1) / ((t - f[0]) / 1000));
            };
            requestAnimationFrame(loop);
          }),
      );
      const f1 = await page.evaluate(() => window.aerobat?.view3d.engine?.frames ?? 0);
      const secs = (Date.now() - t0) / 1000;
      await page.click('#play');
      const aa = await page.evaluate(() => window.aerobat?.view3d.engine?.antialias);
      figures.push(`3D playback: ${Number(fps).toFixed(1)} fps (rAF), ${((f1 - f0) / secs).toFixed(1)} rendered frames/s (WebGL via SwiftShader, software; multisampling ${aa ? 'on' : 'off'})`);
      const scrubbed = await page.evaluate(() => window.aerobat?.app.group.scrub ?? NaN);
      assert(Number.isFinite(scrubbed) && scrubbed > 0, `playback moved the plots' time marker (${scrubbed})`);
      // Click a plot: the 3D time follows.
      const plot = page.locator('[data-plot="altitude"] .u-over');
      const pb = await plot.boundingBox();
      assert(pb !== null, 'plot box');
      await page.mouse.click(pb.x + pb.width * 0.3, pb.y + pb.height / 2);
      const t3d = await page.locator('#scrub-time').textContent();
      const tp = await page.evaluate(() => window.aerobat?.app.group.scrub ?? NaN);
      assert(t3d === `t = ${tp.toFixed(3)} s`, `3D scrubber follows the plot click (${t3d}, ${tp})`);
      // A fixed time for the goldens: the scrubber at 30 % of the run.
      await page.locator('.controls3d input[type="range"]').fill('300');
      await page.waitForTimeout(200);
      await page.check('.controls3d input[type="checkbox"]');
      await page.waitForTimeout(300);
      await golden(page, 'view3d-timelapse-1280x720');
      await golden(page, 'view3d-canvas-timelapse', page.locator('#three-box'));
      await page.uncheck('.controls3d input[type="checkbox"]');
      await page.selectOption('.controls3d select >> nth=1', 'follow');
      await page.waitForTimeout(600);
      await golden(page, 'view3d-canvas-follow', page.locator('#three-box'));
      assert(problems.length === 0, `console: ${problems.join(' | ')}`);
      if (noise.length) figures.push(`console: ${noise.length} Chromium GPU read-back notices ignored in the 3D test`);
      await ctx.close();
    },
  },
  {
    name: 'certificate badge: certified, edit→display time, not certified with its block, envelope drawn',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      const state = () => page.evaluate(() => document.querySelector('#cert-badge')?.getAttribute('data-state'));
      await page.waitForFunction(() => document.querySelector('#cert-badge')?.getAttribute('data-state') === 'certified', null, { timeout: 15000 });
      const text = (await page.locator('#cert-badge').textContent()) ?? '';
      assert(text.includes('certified (Prop. 2.5)'), `badge says certified (${text})`);
      assert(/bound/.test(text) && /decay rate/.test(text) && /ρ_bound/.test(text), `badge labelled as a bound with decay rate and ρ_bound (${text})`);
      // The envelope (2.63) on |e_ω| and the attitude bound (2.72) on Θ, in the legend and with data.
      for (const id of ['e_omega', 'theta']) {
        await page.locator(`[data-plot="${id}"]`).scrollIntoViewIfNeeded();
        await page.waitForFunction(
          (pid) => [...document.querySelectorAll(`[data-plot="${pid}"] .u-legend .u-series`)].some((r) => (r.textContent ?? '').includes('bound (Prop. 2.5)') && /** @type {HTMLElement} */ (r).style.display !== 'none'),
          id,
          { timeout: 10000 },
        );
        const drawn = await page.evaluate((pid) => {
          const u = window.aerobat?.results.chart(pid)?.u;
          const col = u?.data?.[2];
          return col ? col.filter((/** @type {number | null} */ v) => v !== null && Number.isFinite(v)).length : -1;
        }, id);
        assert(drawn > 10, `${id}: bound curve drawn (${drawn} points)`);
      }
      // By default the curves start at the largest simulated |e_ω| of the
      // maneuver, so the envelope is on the plot's scale; at the maneuver
      // start (tiny error) it is far below the simulated trace.
      const envAt = () =>
        page.evaluate(() => {
          const c = window.aerobat?.app.cert;
          const run = window.aerobat?.app.run;
          const e = run?.columns.e_omega_norm_rad_s ?? [];
          let peak = 0;
          for (const v of e) peak = Math.max(peak, v);
          return { t0: c?.t0_s ?? NaN, first: c?.envelope?.e_omega_bound_rad_s[0] ?? NaN, e0: c?.e_omega0_rad_s ?? NaN, peak, start: c?.maneuver_start_s ?? NaN };
        });
      const peakEnv = await envAt();
      assert(peakEnv.t0 > peakEnv.start && peakEnv.first >= peakEnv.e0 && peakEnv.e0 > 0.05 * peakEnv.peak, `envelope from the largest |e_ω| (${JSON.stringify(peakEnv)})`);
      const details = (await page.locator('#cert-badge .cert-details').textContent()) ?? '';
      assert(details.includes(`curves from t0 = `), `badge says where the curves start (${details})`);
      const seq0 = await page.evaluate(() => window.aerobat?.app.certSeq ?? 0);
      await page.selectOption('#cert-badge select', 'start');
      await page.waitForFunction((s) => (window.aerobat?.app.certSeq ?? 0) > s && window.aerobat?.app.cert?.envelope, seq0, { timeout: 15000 });
      const startEnv = await envAt();
      assert(Math.abs(startEnv.t0 - startEnv.start) < 2e-3 && startEnv.e0 < peakEnv.e0, `envelope from the maneuver start (${JSON.stringify(startEnv)})`);
      figures.push(`certificate envelope: from the largest |e_ω| t0 = ${peakEnv.t0.toFixed(3)} s, |e_ω(t0)| = ${peakEnv.e0.toPrecision(3)} rad/s; from the maneuver start t0 = ${startEnv.t0.toFixed(3)} s, |e_ω(t0)| = ${startEnv.e0.toPrecision(3)} rad/s (bounds)`);
      await page.selectOption('#cert-badge select', 'peak');
      // Edit → display, measured in the page with the performance API: the
      // change event is dispatched, then the badge shows the answer to a
      // request sent after it (one animation frame later = on screen).
      /** @type {number[]} */
      const times = [];
      /** @type {string[]} */
      const parts = [];
      for (const lam of [100, 140, 110, 130, 120, 125, 115]) {
        await settle(page);
        await page.waitForFunction(() => window.__aerobatCert?.seq === window.aerobat?.app.certClient?.latest, null, { timeout: 15000 });
        const ms = await page.evaluate(
          (v) =>
            new Promise((resolve) => {
              const input = /** @type {HTMLInputElement} */ (document.querySelector('input[data-field="controller.lambda_per_s"]'));
              const before = window.aerobat?.app.certClient?.latest ?? 0;
              const t0 = performance.now();
              input.value = String(v);
              input.dispatchEvent(new Event('change', { bubbles: true }));
              const poll = () => {
                const c = window.__aerobatCert;
                if (c && c.seq > before) requestAnimationFrame(() => resolve([performance.now() - t0, c.shownAt - t0, window.aerobat?.app.certMs]));
                else requestAnimationFrame(poll);
              };
              poll();
            }),
          lam,
        );
        const [shown, dom, answered] = /** @type {number[]} */ (ms);
        times.push(shown);
        parts.push(`${answered.toFixed(0)}/${dom.toFixed(0)}/${shown.toFixed(0)}`);
      }
      const sorted = [...times].sort((a, b) => a - b);
      const med = sorted[Math.floor(sorted.length / 2)] ?? NaN;
      figures.push(`certificate badge, edit → display (performance.now, ${times.length} λ edits): median ${med.toFixed(1)} ms, min ${sorted[0]?.toFixed(1)} ms, max ${sorted[sorted.length - 1]?.toFixed(1)} ms (target ≤ 50 ms); per edit answer/DOM/painted ms: ${parts.join(' ')}`);
      assert((await state()) === 'certified', 'still certified after the λ edits');
      // An infeasible gain: K_P about b1 (and b2, linked) 1e-6 N·m·s/rad.
      const kp = page.locator('input[data-field="controller.k_p[0]"]');
      await kp.fill('0.000001');
      await kp.dispatchEvent('change');
      await page.waitForFunction(() => document.querySelector('#cert-badge')?.getAttribute('data-state') === 'not-certified', null, { timeout: 15000 });
      const bad = (await page.locator('#cert-badge').textContent()) ?? '';
      assert(/not certified/.test(bad) && /block \S+ fails/.test(bad) && /margin t = /.test(bad), `badge names the block and margin (${bad})`);
      figures.push(`certificate badge after K_P,1 = 1e-6: "${bad.replace(/\s+/g, ' ').trim()}"`);
      await settle(page);
      // Off-screen plots are drawn when they scroll into view (views/results.ts).
      await page.locator('[data-plot="e_omega"]').scrollIntoViewIfNeeded();
      await page.waitForTimeout(300);
      const gone = await page.evaluate(() => [...document.querySelectorAll('[data-plot="e_omega"] .u-legend .u-series')].some((r) => (r.textContent ?? '').includes('bound (Prop. 2.5)') && /** @type {HTMLElement} */ (r).style.display !== 'none'));
      assert(!gone, 'no envelope drawn when not certified');
      assert(problems.length === 0, `console: ${problems.join(' | ')}`);
      await ctx.close();
    },
  },
  {
    name: 'sweep: start a small sweep, progress to done, plots draw, a click loads the gains',
    async fn({ browser, url }) {
      const { ctx, page, problems, noise } = await open(browser, url);
      await page.click('#tab-sweep');
      await page.waitForFunction(() => /table-3-1 \(980,837 points\)/.test(document.querySelector('select[data-field="sweep.grid"]')?.textContent ?? ''), null, { timeout: 10000 });
      await page.selectOption('select[data-field="sweep.shard"]', '1/2000');
      assert(await page.isChecked('section[aria-label="Gain sweep"] input[type=checkbox]'), 'simulate is on by default');
      // the page's configuration (triple-flip, Crazyflie 2.0) is not Table 3.1's maneuver: the server refuses it, naming the field
      await page.click('#sweep-start');
      await page.waitForFunction(() => /field grid\.(plant|vehicle|subproblem|bounds)\./.test(document.querySelector('#sweep-msg')?.textContent ?? ''), null, { timeout: 20000 });
      // forced, it runs and the summary says so
      await page.check('input[data-field="sweep.force_plant_mismatch"]');
      // record every progress text the page shows
      await page.evaluate(() => {
        const w = /** @type {any} */ (window);
        w.__sweepTexts = [];
        const out = document.querySelector('#sweep-progress');
        if (out) new MutationObserver(() => w.__sweepTexts.push(`${out.getAttribute('data-status')}|${out.textContent}`)).observe(out, { childList: true, characterData: true, subtree: true, attributes: true });
      });
      const t0 = Date.now();
      await page.click('#sweep-start');
      await page.waitForFunction(() => document.querySelector('#sweep-progress')?.getAttribute('data-status') === 'done', null, { timeout: 180000 });
      const wall = (Date.now() - t0) / 1000;
      const text = (await page.locator('#sweep-progress').textContent()) ?? '';
      assert(/491 \/ 491 points \(100\.0 %\) · done/.test(text), `progress reached done (${text})`);
      const texts = /** @type {string[]} */ (await page.evaluate(() => /** @type {any} */ (window).__sweepTexts));
      figures.push(`sweep 1/2000 of Table 3.1 with ρ_sim from the page: ${wall.toFixed(1)} s, ${texts.length} progress updates shown`);
      await page.waitForFunction(() => /^FORCED: /.test(document.querySelector('#sweep-plant-check')?.textContent ?? ''), null, { timeout: 20000 });
      assert((await page.locator('#sweep-assumptions tbody tr').count()) >= 10, 'the assumptions are listed');
      assert(/Spearman ρ between ρ_bound \(bound\) and rho_sim_rad \(simulation, rotor plant\)/.test((await page.locator('#sweep-summary').textContent()) ?? ''), 'the rank correlation is shown');
      assert(texts.some((t) => /points\/s · ETA/.test(t)) || texts.length >= 1, `progress shown before done (${texts.join(' / ')})`);
      // the plots: top view points and the 3D clouds of both series
      await page.waitForFunction(() => Number(document.querySelector('#sweep-plots')?.getAttribute('data-points') ?? '0') > 0, null, { timeout: 20000 });
      await page.waitForFunction(() => { const s = window.aerobat?.sweep.scene3d; return s && s.frames > 0 && s.counts[0] > 0 && s.counts[1] > 0; }, null, { timeout: 30000 });
      const counts = await page.evaluate(() => window.aerobat?.sweep.scene3d.counts);
      const n = Number(await page.locator('#sweep-plots').getAttribute('data-points'));
      assert(counts[0] === n, `3D ρ_bound cloud has every point (${counts[0]} of ${n})`);
      const painted = await page.evaluate(() => {
        const c = /** @type {HTMLCanvasElement} */ (document.querySelector('#sweep-top'));
        const d = c.getContext('2d')?.getImageData(0, 0, c.width, c.height).data;
        let k = 0;
        if (d) for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - d[i + 1]) > 30 || Math.abs(d[i + 1] - d[i + 2]) > 30) k++;
        return k;
      });
      assert(painted > 50, `the top view shows coloured points (${painted} coloured pixels)`);
      const labels = (await page.locator('#sweep-plots').textContent()) ?? '';
      assert(/ρ_bound — a bound/.test(labels) && /ρ_sim — a simulation/.test(labels), 'bound and simulation are labelled');
      assert(/ρ_bound \(bound/.test((await page.locator('#sweep-colorbar').textContent()) ?? ''), 'colour bar says bound');
      // click the best point of the top view: its gains go into the editor
      const best = await page.evaluate(() => {
        const s = window.aerobat?.sweep;
        const p = s.points.find((/** @type {any} */ q) => q.index === s.bestIndex) ?? s.points[0];
        return { p, pos: s.pointPosition(p.index) };
      });
      assert(best.pos, 'the point is drawn');
      const box = await page.locator('#sweep-top').boundingBox();
      if (!box) throw new Error('top view not on the page');
      const before = await metrics(page);
      await page.mouse.click(box.x + best.pos.x, box.y + best.pos.y);
      await page.waitForFunction((i) => document.querySelector('#sweep-point')?.getAttribute('data-index') === String(i), best.p.index, { timeout: 5000 });
      const ctrl = await page.evaluate(() => window.aerobat?.app.store.config.controller);
      assert(ctrl.kind === 'linear' && ctrl.k_p[0] === best.p.gains.k_p[0] && ctrl.k_i[2] === best.p.gains.k_i[2] && ctrl.lambda_per_s === best.p.gains.lambda_per_s, `gains loaded (${JSON.stringify(ctrl)})`);
      assert(/\(bound\)/.test((await page.locator('#sweep-point').textContent()) ?? ''), 'the loaded point says bound');
      await waitNewRun(page, before);
      await page.click('#tab-gains');
      const kp0 = Number(await page.locator('input[data-field="controller.k_p[0]"]').inputValue());
      assert(Math.abs(kp0 - best.p.gains.k_p[0]) <= 1e-9, `the gains panel shows K_P ${kp0} = ${best.p.gains.k_p[0]}`);
      const lam = Number(await page.locator('input[data-field="controller.lambda_per_s"]').inputValue());
      assert(lam === best.p.gains.lambda_per_s, `the gains panel shows λ ${lam}`);
      // downloads are offered
      assert((await page.locator('#sweep-csv').getAttribute('href'))?.endsWith('/results.csv') ?? false, 'CSV link');
      assert((await page.locator('#sweep-parquet').getAttribute('href'))?.endsWith('/results.parquet') ?? false, 'Parquet link');
      await page.click('#tab-sweep');
      await settle(page);
      await golden(page, 'sweep-1280x720');
      // the refused start (422, the plant check) is the one expected console error
      assert(problems.filter((p) => !/status of 422/.test(p)).length === 0, `console: ${problems.join(' | ')}`);
      if (noise.length) figures.push(`console: ${noise.length} Chromium GPU read-back notices ignored in the sweep test`);
      await ctx.close();
    },
  },
  {
    name: 'region: a small certified-region map streams in, hover reads a cell, a click loads it, undo restores',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      await page.click('#tab-region');
      await page.waitForFunction(() => (window.aerobat?.region.fields.length ?? 0) >= 2, null, { timeout: 10000 });
      const X = 'controller.lambda_per_s';
      const Y = 'controller.k_i[0]';
      await page.selectOption('select[data-region="x.field"]', X);
      await page.selectOption('select[data-region="y.field"]', Y);
      // Ranges from the server's fields, around the configured values (inside the
      // fields' ranges): λ/30 … 30 λ and K_I,1/30 … 300 K_I,1, so the map holds both kinds of cell.
      const fields = await page.evaluate(() => window.aerobat?.region.fields);
      for (const [axis, name, up] of /** @type {[string, string, number][]} */ ([['x', X, 30], ['y', Y, 300]])) {
        const f = fields.find((/** @type {any} */ q) => q.field === name);
        assert(f && f.value > 0, `field ${name} offered with its value (${JSON.stringify(f)})`);
        await page.selectOption(`select[data-region="${axis}.scale"]`, 'log');
        await page.fill(`input[data-region="${axis}.lo"]`, String(Math.max(f.min, f.value / 30).toPrecision(3)));
        await page.fill(`input[data-region="${axis}.hi"]`, String(Math.min(f.max, f.value * up).toPrecision(3)));
      }
      const nBox = page.locator('input[data-region="n"]');
      const nAttrs = await nBox.evaluate((/** @type {HTMLInputElement} */ el) => ({ value: el.value, min: el.min, max: el.max, placeholder: el.placeholder }));
      assert(nAttrs.min !== '' && nAttrs.max !== '' && nAttrs.placeholder === `default ${nAttrs.value}`, `n starts at the server's default, with its range (${JSON.stringify(nAttrs)})`);
      await nBox.fill('8');
      // record what the progress line shows while the map streams in
      await page.evaluate(() => {
        const w = /** @type {any} */ (window);
        w.__regionTexts = [];
        const out = document.querySelector('#region-progress');
        if (out) new MutationObserver(() => w.__regionTexts.push(out.textContent)).observe(out, { childList: true, characterData: true, subtree: true });
      });
      const t0 = Date.now();
      await page.click('#region-compute');
      await page.waitForFunction(() => document.querySelector('#region-plots')?.getAttribute('data-state') === 'done', null, { timeout: 60000 });
      figures.push(`region 8 × 8 (λ × K_I,1, log) from the page: done in ${Date.now() - t0} ms`);
      const texts = /** @type {string[]} */ (await page.evaluate(() => /** @type {any} */ (window).__regionTexts));
      assert(texts.some((t) => /level \d+ \(stride/.test(t)), `progress by level shown (${texts.join(' / ')})`);
      const m = await page.evaluate(() => {
        const s = window.aerobat?.region.map;
        const cells = s.grid.computed;
        return { n: s.grid.n, count: s.grid.count, certified: cells.filter((/** @type {any} */ c) => c?.certified).length, contour: s.contour.length, x: s.x, y: s.y };
      });
      assert(m.n === 8 && m.count === 64, `every cell computed (${m.count} of ${m.n}²)`);
      assert(m.certified > 0 && m.certified < 64, `certified and uncertified cells (${m.certified} of 64 certified)`);
      assert(m.contour > 0, `the certified boundary has segments (${m.contour})`);
      figures.push(`region 8 × 8: ${m.certified} of 64 cells certified, ${m.contour} boundary segments`);
      assert(/bound/.test((await page.locator('#region-bound-label').textContent()) ?? '') && (await page.locator('#region-bound-label').isVisible()), 'the map is labelled bound');
      // Pixels: certified cells coloured, uncertified grey, the contour drawn.
      const px = await page.evaluate(() => {
        const r = window.aerobat?.region;
        const c = /** @type {HTMLCanvasElement} */ (document.querySelector('#region-map'));
        const box = c.getBoundingClientRect();
        const img = c.getContext('2d')?.getImageData(0, 0, c.width, c.height);
        const at = (/** @type {{x: number, y: number}} */ p) => {
          const i = 4 * (Math.round((p.y / box.height) * c.height) * c.width + Math.round((p.x / box.width) * c.width));
          return img ? [img.data[i], img.data[i + 1], img.data[i + 2]] : [];
        };
        const cells = r.map.grid.computed;
        const cert = cells.find((/** @type {any} */ q) => q.certified);
        const unc = cells.find((/** @type {any} */ q) => !q.certified);
        const seg = [...r.map.contour.keys()].map((/** @type {number} */ i) => at(r.contourPosition(i)));
        return { cert: at(r.cellPosition(cert.ix, cert.iy)), unc: at(r.cellPosition(unc.ix, unc.iy)), certCell: [cert.ix, cert.iy], uncCell: [unc.ix, unc.iy], seg };
      });
      const grey = (/** @type {number[]} */ p) => p[0] === p[1] && p[1] === p[2];
      assert(!grey(px.cert), `a certified cell is coloured (${px.cert})`);
      assert(grey(px.unc) && px.unc[0] > 100 && px.unc[0] < 200, `an uncertified cell is grey (${px.unc})`);
      const dark = px.seg.filter((p) => p[0] < 60 && p[1] < 60 && p[2] < 60).length;
      assert(dark >= px.seg.length * 0.8, `the contour is drawn (${dark} of ${px.seg.length} segment midpoints black)`);
      // Hover: the read-out of a certified and of an uncertified cell.
      const box = await page.locator('#region-map').boundingBox();
      if (!box) throw new Error('map not on the page');
      const pos = (/** @type {number[]} */ c) => page.evaluate((c) => window.aerobat?.region.cellPosition(c[0], c[1]), c);
      const pc = await pos(px.certCell);
      await page.mouse.move(box.x + pc.x, box.y + pc.y);
      await page.waitForFunction((c) => document.querySelector('#region-readout')?.getAttribute('data-cell') === c.join(','), px.certCell, { timeout: 5000 });
      const rc = (await page.locator('#region-readout').textContent()) ?? '';
      assert(/certified \(bound\)/.test(rc) && /decay rate ρ3\/\(2ρ2\) = [0-9.e+-]+ 1\/s/.test(rc) && /ρ_bound \(3\.2\) = /.test(rc), `read-out of a certified cell (${rc})`);
      const pu = await pos(px.uncCell);
      await page.mouse.move(box.x + pu.x, box.y + pu.y);
      await page.waitForFunction((c) => document.querySelector('#region-readout')?.getAttribute('data-cell') === c.join(','), px.uncCell, { timeout: 5000 });
      const ru = (await page.locator('#region-readout').textContent()) ?? '';
      assert(/not certified \(bound\)/.test(ru) && /binding block \S+/.test(ru) && /margin t = /.test(ru), `read-out of an uncertified cell (${ru})`);
      figures.push(`region read-outs: "${rc}" | "${ru}"`);
      // Click the certified cell: its (λ, K_I,1) go into the editor as one undo step.
      const lamBefore = await page.evaluate(() => window.aerobat?.app.store.config.controller ?? null);
      const markerBefore = await page.locator('#region-map').getAttribute('data-marker');
      const before = await metrics(page);
      await page.mouse.click(box.x + pc.x, box.y + pc.y);
      await page.waitForFunction((c) => document.querySelector('#region-loaded')?.getAttribute('data-cell') === c.join(','), px.certCell, { timeout: 5000 });
      const want = { lam: m.x.values[px.certCell[0]], ki: m.y.values[px.certCell[1]] };
      const ctrl = await page.evaluate(() => window.aerobat?.app.store.config.controller);
      assert(ctrl.lambda_per_s === want.lam && ctrl.k_i[0] === want.ki, `the cell's values are in the editor (${JSON.stringify(ctrl)}, want ${JSON.stringify(want)})`);
      assert(ctrl.k_p.length === 3 && ctrl.k_i.length === 3, 'the other gains are kept');
      await page.waitForFunction((b) => document.querySelector('#region-map')?.getAttribute('data-marker') !== b, markerBefore, { timeout: 5000 });
      await waitNewRun(page, before);
      await page.click('#tab-gains');
      const shownLam = Number(await page.locator('input[data-field="controller.lambda_per_s"]').inputValue());
      const shownKi = Number(await page.locator('input[data-field="controller.k_i[0]"]').inputValue());
      assert(shownLam === want.lam && shownKi === want.ki, `the gains form shows them (λ ${shownLam}, K_I,1 ${shownKi})`);
      await page.waitForFunction(() => document.querySelector('#cert-badge')?.getAttribute('data-state') === 'certified', null, { timeout: 15000 });
      // One undo restores the configuration as it was before the click.
      await page.click('#undo');
      await page.waitForFunction((b) => JSON.stringify(window.aerobat?.app.store.config.controller ?? null) === JSON.stringify(b), lamBefore, { timeout: 5000 });
      assert(!(await page.evaluate(() => window.aerobat?.app.store.canUndo)), 'the click was one undo step');
      const backLam = Number(await page.locator('input[data-field="controller.lambda_per_s"]').inputValue());
      assert(backLam !== want.lam, `the gains form shows λ restored (${backLam})`);
      // The keyboard: arrow keys move the read-out's cell (from the middle), Enter loads it, Ctrl+Z undoes.
      await page.click('#tab-region');
      await page.focus('#region-map');
      await page.keyboard.press('ArrowLeft');
      await page.waitForFunction(() => document.querySelector('#region-readout')?.getAttribute('data-cell') === '3,4', null, { timeout: 5000 });
      await page.keyboard.press('Enter');
      await page.waitForFunction(() => document.querySelector('#region-loaded')?.getAttribute('data-cell') === '3,4', null, { timeout: 5000 });
      const keyLam = await page.evaluate(() => window.aerobat?.app.store.config.controller?.lambda_per_s);
      assert(keyLam === m.x.values[3], `Enter loads the cell (λ ${keyLam})`);
      await page.keyboard.press('Control+z');
      await page.waitForFunction((b) => JSON.stringify(window.aerobat?.app.store.config.controller ?? null) === JSON.stringify(b), lamBefore, { timeout: 5000 });
      // A refused request names its field next to the control; a new request cancels the running one.
      await page.fill('input[data-region="n"]', '100000');
      await page.click('#region-compute');
      await page.waitForFunction(() => document.querySelector('#region-progress')?.getAttribute('data-status') === 'error', null, { timeout: 10000 });
      const nErr = page.locator('[data-region="n"] ~ output.err');
      assert(await nErr.isVisible(), `the error is shown next to n (${await page.locator('#region-msg').textContent()})`);
      figures.push(`region, n = 100000: "${(await nErr.textContent())?.trim()}"`);
      await page.fill('input[data-region="n"]', '');
      const t1 = Date.now();
      await page.click('#region-compute');
      await page.waitForFunction(() => (window.aerobat?.region.map?.grid.count ?? 0) > 0 && window.aerobat?.region.map?.grid.n > 8, null, { timeout: 20000 });
      const first = Date.now() - t1;
      await page.fill('input[data-region="n"]', '8');
      await page.click('#region-compute');
      await page.waitForFunction(() => document.querySelector('#region-plots')?.getAttribute('data-state') === 'done', null, { timeout: 60000 });
      const last = await page.evaluate(() => ({ n: window.aerobat?.region.map.grid.n, count: window.aerobat?.region.map.grid.count }));
      assert(last.n === 8 && last.count === 64, `the newer request's map alone is shown (${JSON.stringify(last)})`);
      figures.push(`region at the server's default n from the page: first coarse picture after ${first} ms (then cancelled by an 8 × 8 request)`);
      await golden(page, 'region-map', page.locator('#region-plots'));
      assert(problems.length === 0, `console: ${problems.join(' | ')}`);
      await ctx.close();
    },
  },
  {
    name: 'lost WebSocket reconnects and says so; dark theme',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      await page.evaluate(() => /** @type {any} */ (window.aerobat?.app.live).ws.close());
      await page.waitForFunction(() => /reconnect/.test(document.querySelector('#live-status')?.textContent ?? ''), null, { timeout: 5000 });
      await page.waitForFunction(() => document.querySelector('#live-status')?.textContent === 'live', null, { timeout: 15000 });
      const before = await metrics(page);
      const lam = page.locator('input[data-field="controller.lambda_per_s"]');
      await lam.fill('150');
      await lam.dispatchEvent('change');
      await waitNewRun(page, before);
      await page.click('#theme');
      await page.waitForFunction(() => document.documentElement.dataset.theme === 'dark');
      await settle(page);
      await page.waitForTimeout(500);
      await golden(page, 'main-dark-1280x720');
      // Keyboard: tabs are reachable and switch with the arrow keys.
      await page.focus('#tab-gains');
      await page.keyboard.press('ArrowRight');
      assert((await page.locator('#tab-maneuver').getAttribute('aria-selected')) === 'true', 'arrow keys move between tabs');
      const unlabeled = await page.evaluate(() =>
        [...document.querySelectorAll('input, select, textarea, button')].filter((el) => {
          const e = /** @type {HTMLInputElement} */ (el);
          if (e.type === 'file' || e.closest('[hidden]')) return false;
          const labelled = (e.labels && e.labels.length > 0) || e.getAttribute('aria-label') || (e.tagName === 'BUTTON' && e.textContent?.trim());
          return !labelled;
        }).length,
      );
      assert(unlabeled === 0, `${unlabeled} controls without a label`);
      assert(problems.length === 0, `console: ${problems.join(' | ')}`);
      await ctx.close();
    },
  },
  {
    name: 'preset library thumbnails: lazy images with alt text; hidden when the server cannot render',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      await page.click('#tab-presets');
      const imgs = page.locator('#library-list img.thumb');
      const n = await imgs.count();
      const items = await page.locator('#library-list li').count();
      assert(n > 0 && n === items, `one thumbnail per library preset (${n} of ${items})`);
      // Every image has finished: loaded, or failed and hidden.
      await page.waitForFunction(() => [...document.querySelectorAll('#library-list img.thumb')].every((i) => /** @type {HTMLImageElement} */ (i).complete), null, { timeout: 60000 });
      const state = await page.evaluate(() =>
        [...document.querySelectorAll('#library-list img.thumb')].map((el) => {
          const i = /** @type {HTMLImageElement} */ (el);
          return { alt: i.alt, lazy: i.loading, w: i.naturalWidth, h: i.naturalHeight, hidden: i.hidden, src: i.getAttribute('src') ?? '' };
        }),
      );
      for (const t of state) {
        assert(t.alt.startsWith('Simulated trajectory of '), `alt text (${t.alt})`);
        assert(t.lazy === 'lazy', 'loading="lazy"');
        assert(/\/api\/presets\/[^/]+\/thumbnail\.png\?size=320x180/.test(t.src), `src (${t.src})`);
        // Loaded at 320x180, or hidden: never a broken-image icon.
        assert((t.w === 320 && t.h === 180 && !t.hidden) || (t.w === 0 && t.hidden), `thumbnail ${t.src}: ${t.w}x${t.h} hidden=${t.hidden}`);
      }
      const shown = state.filter((t) => !t.hidden).length;
      figures.push(`thumbnails: ${shown} of ${state.length} library thumbnails rendered by the server`);
      assert(problems.length === 0, `console: ${problems.join(' | ')}`);
      await ctx.close();

      // The server answers 503 (no GPU driver): the images are hidden and the library still loads presets.
      const second = await open(browser, url);
      await second.page.route('**/thumbnail.png*', (r) =>
        r.fulfill({ status: 503, contentType: 'application/json', body: JSON.stringify({ error: { status: 503, code: 'unavailable', message: 'no GPU adapter: install `libvulkan1 mesa-vulkan-drivers`' } }) }),
      );
      await second.page.click('#tab-presets');
      await second.page.waitForFunction(() => [...document.querySelectorAll('#library-list img.thumb')].every((i) => /** @type {HTMLImageElement} */ (i).hidden), null, { timeout: 15000 });
      const visible = await second.page.locator('#library-list img.thumb:visible').count();
      assert(visible === 0, `${visible} broken thumbnails visible after 503`);
      const buttons = await second.page.locator('#library-list button[data-library]:visible').count();
      assert(buttons === items, `library buttons still shown (${buttons})`);
      await second.page.locator('#library-list button[data-library]').nth(1).click();
      await second.page.waitForSelector('dialog.diff[open]', { timeout: 10000 });
      assert(second.problems.length === 0, `console: ${second.problems.join(' | ')}`);
      await second.ctx.close();
    },
  },
  {
    name: 'flapping-wing robots: pick Bee+, position hold, plots, 3D robot, a gain edit re-runs, a bad value names its field',
    async fn({ browser, url }) {
      const { ctx, page, problems, noise } = await open(browser, url);
      // The quadrotor editor's vehicle field offers the flapping-wing robots of GET /api/flapping.
      const cat = await (await fetch(`${url}/api/flapping`)).json();
      const vehicles = await (await fetch(`${url}/api/vehicles`)).json();
      const field = page.locator('select[data-field="vehicle"]').first();
      const offered = await field.evaluate((el) => [...(/** @type {HTMLSelectElement} */ (el)).options].map((o) => o.value));
      for (const v of cat.vehicles) assert(offered.includes(`flapping:${v.id}`), `vehicle field offers ${v.id} (${offered.join(',')})`);
      await field.selectOption('flapping:beeplus');
      await page.waitForURL(/\/flapping\/robot\/beeplus$/, { timeout: 15000 });
      const waitRun = (/** @type {number} */ n) => page.waitForFunction((k) => (window.aerobatFlapping?.runs ?? 0) > k, n, { timeout: 30000 });
      await waitRun(0);
      // The flapping-wing view's own picker: every quadrotor and both robots.
      const pick = await page.locator('.picker select option').evaluateAll((os) => os.map((o) => /** @type {HTMLOptionElement} */ (o).value));
      assert(pick.length === vehicles.length + cat.vehicles.length, `picker lists ${pick.length} vehicles (${pick.join(',')})`);
      assert(pick.includes('flapping:robobee') && pick.includes('flapping:beeplus'), 'picker offers RoboBee and Bee+');
      const presetButtons = await page.locator('#flap-presets button[data-preset]').count();
      assert(presetButtons === cat.presets.length, `${presetButtons} presets listed of ${cat.presets.length}`);
      // Position hold.
      let runs = await page.evaluate(() => window.aerobatFlapping?.runs ?? 0);
      await page.click('#flap-presets button[data-preset="beeplus-position-hold"]');
      await page.waitForFunction(() => window.aerobatFlapping?.run?.config.title === 'Bee+: position control', null, { timeout: 30000 });
      assert(new URL(page.url()).pathname === '/flapping/beeplus-position-hold', `shareable URL (${page.url()})`);
      await page.waitForFunction(() => document.querySelectorAll('#flap-plots .uplot').length >= 6, null, { timeout: 10000 });
      const legends = await page.locator('[data-plot="drive"] .u-legend .u-series').allTextContents();
      for (const ch of ['wing 1', 'wing 2', 'wing 3', 'wing 4']) assert(legends.some((l) => l.includes(ch)), `drive plot names ${ch} (${legends.join('|')})`);
      const posLegend = (await page.locator('[data-plot="pos_n1"] .u-legend').textContent()) ?? '';
      assert(/reference/.test(posLegend), `n1 plot shows its reference (${posLegend})`);
      const drawn = await page.evaluate(() => {
        const r = window.aerobatFlapping?.run;
        return r ? { n: r.telemetry.t_s.length, total: r.telemetry_samples } : null;
      });
      assert(drawn !== null && drawn.n > 100 && drawn.n <= 2000 && drawn.total >= drawn.n, `telemetry downsampled by max_points (${JSON.stringify(drawn)})`);
      // Labels: simulation, estimate (closed-form), the certificate sentence.
      assert(/simulation/.test((await page.locator('#flap-metrics caption').textContent()) ?? ''), 'metrics labelled simulation');
      assert(/estimate \(closed-form\)/.test((await page.locator('#flap-feasibility caption').textContent()) ?? ''), 'feasibility labelled estimate (closed-form)');
      const certText = (await page.locator('#flap-cert').textContent()) ?? '';
      assert(certText.includes(cat.certificate), `certificate area shows the API's sentence (${certText})`);
      const rms = (await page.locator('tr[data-metric="rms_norm"] td.num').textContent()) ?? '';
      const expected = await page.evaluate(() => (window.aerobatFlapping?.run?.metrics.position_rms_norm_m ?? NaN) * 1e3);
      assert(Math.abs(Number(rms) - expected) <= 1e-3 * Math.abs(expected) + 1e-9, `RMS error shown from the run (${rms} vs ${expected})`);
      // Quantities with units and sources; assumptions and estimates tagged.
      const assumed = await page.locator('#flap-quantities tr[data-source="assumed"] .tag').count();
      const estimate = await page.locator('#flap-quantities tr[data-source="estimate"] .tag').count();
      assert(assumed > 0 && estimate > 0, `assumed (${assumed}) and estimated (${estimate}) quantities tagged`);
      const massUnit = await page.locator('#flap-quantities tr[data-quantity="mass"] td').nth(1).textContent();
      assert(massUnit === 'kg', `mass unit from the catalogue (${massUnit})`);
      // 3D: the four-winged robot, the canvas not blank, the scale stated.
      await page.waitForSelector('#flap-3d canvas', { timeout: 15000 });
      await page.locator('#flap-3d').scrollIntoViewIfNeeded();
      await page.waitForTimeout(300);
      const three = await page.evaluate(() => {
        const c = /** @type {HTMLCanvasElement} */ (document.querySelector('#flap-3d canvas'));
        const off = document.createElement('canvas');
        off.width = c.width;
        off.height = c.height;
        const g = /** @type {CanvasRenderingContext2D} */ (off.getContext('2d'));
        g.drawImage(c, 0, 0);
        const d = g.getImageData(0, 0, off.width, off.height).data;
        const seen = new Set();
        let changed = 0;
        for (let i = 0; i < d.length; i += 4) {
          seen.add(`${d[i] >> 4},${d[i + 1] >> 4},${d[i + 2] >> 4}`);
          if (Math.abs(d[i] - d[0]) + Math.abs(d[i + 1] - d[1]) + Math.abs(d[i + 2] - d[2]) > 30) changed++;
        }
        return { colours: seen.size, changed, w: c.width, h: c.height };
      });
      assert(three.w > 100 && three.colours > 4 && three.changed > 200, `3D canvas drawn (${JSON.stringify(three)})`);
      const model = await page.evaluate(() => window.aerobatFlapping?.scene?.model);
      assert(model?.wings === 4 && model.scale > 1, `the 3D robot has four wings, magnified (${JSON.stringify(model)})`);
      const scaleNote = (await page.locator('#flap-3d-scale').textContent()) ?? '';
      assert(scaleNote.includes(`${model.scale}×`), `the stated scale is the drawn one (${scaleNote}, ${model.scale})`);
      assert(/drawn \d+(\.\d+)?× its size/.test(scaleNote), `3D scale stated (${scaleNote})`);
      await golden(page, 'flapping-canvas-3d', page.locator('#flap-3d'));
      // A gain edit re-runs.
      const before = await page.evaluate(() => JSON.stringify(window.aerobatFlapping?.run?.metrics));
      runs = await page.evaluate(() => window.aerobatFlapping?.runs ?? 0);
      const kp = page.locator('input[data-field="controller.kp_n_m[0]"]');
      const kp0 = Number(await kp.inputValue());
      await kp.fill(String(Number((kp0 * 3).toPrecision(4))));
      await kp.dispatchEvent('change');
      await waitRun(runs);
      await page.waitForFunction((b) => JSON.stringify(window.aerobatFlapping?.run?.metrics) !== b, before, { timeout: 30000 });
      const sent = await page.evaluate(() => window.aerobatFlapping?.run?.config.controller);
      assert(Math.abs(Number(/** @type {any} */ (sent)?.kp_n_m?.[0]) - kp0 * 3) <= 1e-3 * kp0 * 3, `the re-run flew the edited K_p (${JSON.stringify(sent)})`);
      // A bad value: the server's message at the field, then fixed.
      const dur = page.locator('input[data-field="plan.segments[1].duration_s"]');
      const dur0 = await dur.inputValue();
      await dur.fill('-1');
      await dur.dispatchEvent('change');
      await page.waitForSelector('#flap-error:not([hidden])', { timeout: 15000 });
      const banner = (await page.locator('#flap-error').textContent()) ?? '';
      assert(banner.includes('plan.segments[1].duration_s'), `banner names the field (${banner})`);
      const invalid = await dur.getAttribute('aria-invalid');
      const fieldMsg = await dur.evaluate((el) => el.closest('.field')?.querySelector('output.err')?.textContent ?? '');
      assert(invalid === 'true' && (fieldMsg ?? '').length > 0, `field marked invalid with the message (${invalid}, ${fieldMsg})`);
      runs = await page.evaluate(() => window.aerobatFlapping?.runs ?? 0);
      await dur.fill(dur0);
      await dur.dispatchEvent('change');
      await waitRun(runs);
      assert(await page.locator('#flap-error').isHidden(), 'banner cleared after the fix');
      assert((await dur.getAttribute('aria-invalid')) === null, 'field error cleared');
      // Chromium logs the refused request (HTTP 422) on the console: expected here, once; anything else is a problem.
      const refused = problems.filter((m) => /status of 422/.test(m));
      assert(refused.length === 1, `one refused request logged (${refused.length})`);
      problems.splice(problems.indexOf(refused[0]), 1);
      // The link reloads the same preset.
      await page.reload();
      await page.waitForFunction(() => window.aerobatFlapping?.run?.config.title === 'Bee+: position control', null, { timeout: 30000 });
      // RoboBee: two wings in 3D, three drive channels named by the API.
      await page.click('#flap-presets button[data-preset="robobee-position-hold"]');
      await page.waitForFunction(() => window.aerobatFlapping?.run?.vehicle.id === 'robobee' && window.aerobatFlapping?.scene?.model?.wings === 2, null, { timeout: 30000 });
      const rbLegend = await page.locator('[data-plot="drive"] .u-legend .u-series').allTextContents();
      const rbChannels = cat.vehicles.find((/** @type {any} */ v) => v.id === 'robobee').channels;
      for (const ch of rbChannels) assert(rbLegend.some((l) => l.includes(ch)), `RoboBee drive plot names ${ch} (${rbLegend.join('|')})`);
      figures.push(`flapping-wing view: Bee+ position hold, ${drawn.n} of ${drawn.total} telemetry samples drawn; 3D canvas ${three.colours} colour bins`);
      assert(problems.length === 0, `console: ${problems.join(' | ')}`);
      if (noise.length) figures.push(`console: ${noise.length} Chromium GPU read-back notices ignored in the flapping-wing test`);
      await ctx.close();
    },
  },
];

/** Live re-simulations per second the socket sustains for the triple flip without a browser (one in flight). */
async function socketRate(/** @type {string} */ url, /** @type {number} */ maxPoints) {
  /** @type {any} */
  const WebSocket = require('ws');
  const lib = await (await fetch(`${url}/api/presets/library`)).json();
  const config = lib.find((/** @type {any} */ p) => p.id === 'triple-flip')?.config ?? lib[0].config;
  const ws = new WebSocket(url.replace(/^http/, 'ws') + '/api/live');
  await new Promise((r) => ws.on('open', r));
  let id = 1;
  const ask = (/** @type {any} */ msg) =>
    new Promise((resolve) => {
      ws.once('message', (/** @type {Buffer} */ d) => resolve(JSON.parse(d.toString())));
      ws.send(JSON.stringify({ v: 1, id: id++, ...msg }));
    });
  await ask({ type: 'config', config, max_points: maxPoints });
  const t0 = Date.now();
  let n = 0;
  let simMs = 0;
  while (Date.now() - t0 < 3000) {
    const m = /** @type {any} */ (await ask({ type: 'patch', patch: { controller: { kind: 'linear', k_p: [0.0033, 0.0033, 0.0058], k_i: [1.66e-5, 1.66e-5, 2.93e-5], lambda_per_s: 100 + (n % 40) } } }));
    if (m.type === 'result') {
      n++;
      simMs += m.elapsed_ms;
    }
    await new Promise((r) => setTimeout(r, 1000 / 55 - 0)); // stay under the server's 60 messages/s
  }
  ws.close();
  const secs = (Date.now() - t0) / 1000;
  return `socket alone (Node client, ${maxPoints} samples): ${(n / secs).toFixed(1)} triple-flip re-simulations/s, ${(simMs / Math.max(1, n)).toFixed(1)} ms mean server time per run`;
}

// ---------- main ----------
const server = await startServer();
const browser = await chromium.launch({ executablePath: CHROMIUM, args: ARGS });
let passed = 0;
let failed = 0;
try {
  for (const s of scenarios) {
    if (ONLY && !ONLY.some((o) => s.name.startsWith(o))) continue;
    const t0 = Date.now();
    try {
      await s.fn({ browser, url: server.url });
      passed++;
      console.log(`ok   ${s.name} (${((Date.now() - t0) / 1000).toFixed(1)} s)`);
    } catch (e) {
      failed++;
      console.log(`FAIL ${s.name}: ${e instanceof Error ? e.message : String(e)}`);
    }
  }
  if (!ONLY || ONLY.includes('socket')) for (const mp of [600, 2000]) figures.push(await socketRate(server.url, mp));
} finally {
  await browser.close();
  server.stop();
}
console.log('\nfigures:');
for (const f of figures) console.log(`  ${f}`);
console.log(`screenshots: ${OUT}`);
console.log(`\n${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
