// @ts-check
// End-to-end tests of the web front end in Debian's headless Chromium,
// driven by playwright-core, against a real `aerobat serve` on loopback.
//
//   AEROBAT_BIN=/path/to/aerobat npm run e2e        (from web/, after npm run build)
//   AEROBAT_BIN=mock npm run e2e                    (the fixture server tests/e2e/mock-server.mjs)
//   UPDATE_GOLDENS=1 ...                            (rewrite tests/e2e/goldens/*.png)
//   GOLDEN_DATA=1 ...                               (goldens include the simulated content; goldens-data/)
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
const GOLDENS = path.join(here, process.env.GOLDEN_DATA === '1' ? 'goldens-data' : 'goldens');
const OUT = process.env.E2E_OUT ?? path.join(os.tmpdir(), 'aerobat-e2e');
const UPDATE = process.env.UPDATE_GOLDENS === '1';
const ONLY = process.env.E2E_ONLY ? process.env.E2E_ONLY.split(',') : null;
/** Largest share of pixels allowed to differ from a golden. */
const TOLERANCE = Number(process.env.GOLDEN_TOLERANCE ?? '0.03');
/** Compare the simulated content too (plots, numbers, 3D), e.g. for a fixed server build. */
const GOLDEN_DATA = process.env.GOLDEN_DATA === '1';

fs.mkdirSync(OUT, { recursive: true });
fs.mkdirSync(GOLDENS, { recursive: true });

// ---------- server ----------
/** @returns {Promise<{ url: string, stop: () => void }>} */
async function startServer() {
  const bin = process.env.AEROBAT_BIN;
  if (!bin) throw new Error('set AEROBAT_BIN to the aerobat binary (or "mock" for the fixture server)');
  const dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'aerobat-e2e-data-'));
  const webDir = path.join(repo, 'web/dist');
  if (!fs.existsSync(path.join(webDir, 'index.html'))) throw new Error('web/dist is missing: run npm run build first');
  const serveArgs = ['serve', '--addr', '127.0.0.1:0', '--data-dir', dataDir, '--web-dir', webDir];
  const child =
    bin === 'mock'
      ? spawn(process.execPath, [path.join(here, 'mock-server.mjs'), ...serveArgs], { stdio: ['ignore', 'pipe', 'pipe'] })
      : spawn(bin, serveArgs, { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, RUST_LOG: process.env.RUST_LOG ?? 'warn' } });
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
  // the 3D view has its own element golden. Unless GOLDEN_DATA=1, what the
  // simulator computes (plot canvases, numbers, the 3D canvas) is masked too,
  // so the goldens check the interface and a change of the physics does not
  // break them; the scenarios check the data themselves.
  const masks = [page.locator('#rate'), page.locator('#busy'), page.locator('#saved-list'), page.locator('#three-box')];
  if (!GOLDEN_DATA) {
    for (const sel of ['img.thumb', '.uplot canvas', 'td.num', 'td.delta', '.metrics caption', '.warnings', '#maneuver-numbers dd', '#feasibility', '#scrub-time', 'input[data-field^="maneuver.segments"]', '.segment legend'])
      masks.push(page.locator(sel));
  }
  if (element && !GOLDEN_DATA) {
    const out = path.join(OUT, `${name}.png`);
    fs.writeFileSync(out, await element.screenshot({ animations: 'disabled', caret: 'hide' }));
    shots.push(out);
    figures.push(`golden ${name}: saved, compared only with GOLDEN_DATA=1 (simulated content)`);
    return;
  }
  const buf = element
    ? await element.screenshot({ animations: 'disabled', caret: 'hide' })
    : await page.screenshot({ animations: 'disabled', caret: 'hide', mask: masks });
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
  await page.waitForFunction(() => document.querySelectorAll('#plots .uplot').length >= 8, null, { timeout: 10000 });
}

/** The metrics of the latest run (JSON text, for exact comparison). */
function metrics(/** @type {import('playwright-core').Page} */ page) {
  return page.evaluate(() => JSON.stringify(window.aerobat?.app.run?.metrics));
}

/** Waits until the run differs from `before` (a metrics JSON). */
async function waitNewRun(/** @type {import('playwright-core').Page} */ page, /** @type {string} */ before) {
  await page.waitForFunction((b) => JSON.stringify(window.aerobat?.app.run?.metrics) !== b && !document.querySelector('#busy')?.textContent, before, { timeout: 15000 });
}

async function settle(/** @type {import('playwright-core').Page} */ page) {
  await page.waitForFunction(() => !document.querySelector('#busy')?.textContent, null, { timeout: 15000 });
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
        assert((await page.locator('#plots .uplot').count()) === 8, 'eight plots');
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
      const kp = page.locator('input[data-field="controller.kp[0]"]');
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
      const linked = await page.locator('input[data-field="controller.kp[1]"]').inputValue();
      assert(Number(linked) === Number((v * 0.3).toPrecision(4)), `roll and pitch linked (${linked})`);
      const series = await page.evaluate(() => document.querySelectorAll('[data-plot="omega_b1"] .u-legend .u-series').length);
      assert(series >= 4, `ghost series present (${series} legend rows)`);
      await settle(page);
      await golden(page, 'gain-edit-ghost-1280x720');
      // Drag the λ slider for a while: live re-simulations per second.
      const slider = page.locator('input[data-field-slider="controller.lambda"]');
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
      const lam = page.locator('input[data-field="controller.lambda"]');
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
      const lam2 = await fresh.page.locator('input[data-field="controller.lambda"]').inputValue();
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
      const kp = page.locator('input[data-field="controller.kp[0]"]');
      const v = Number(await kp.inputValue());
      const before = await metrics(page);
      await kp.fill(String(Number((v * 2).toPrecision(4))));
      await kp.dispatchEvent('change');
      await waitNewRun(page, before);
      await page.click('#pin-run');
      await page.waitForSelector('#compare-table');
      const cols = await page.locator('#compare-table thead th').count();
      assert(cols === 4, `metric + current + 2 pins (${cols})`);
      const legend = await page.evaluate(() => document.querySelectorAll('[data-plot="altitude"] .u-legend .u-series').length);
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
      figures.push(`3D playback: ${Number(fps).toFixed(1)} fps (rAF), ${((f1 - f0) / secs).toFixed(1)} rendered frames/s (WebGL via SwiftShader, software)`);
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
    name: 'lost WebSocket reconnects and says so; dark theme',
    async fn({ browser, url }) {
      const { ctx, page, problems } = await open(browser, url);
      await page.evaluate(() => /** @type {any} */ (window.aerobat?.app.live).ws.close());
      await page.waitForFunction(() => /reconnect/.test(document.querySelector('#live-status')?.textContent ?? ''), null, { timeout: 5000 });
      await page.waitForFunction(() => document.querySelector('#live-status')?.textContent === 'live', null, { timeout: 15000 });
      const before = await metrics(page);
      const lam = page.locator('input[data-field="controller.lambda"]');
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
    const m = /** @type {any} */ (await ask({ type: 'patch', patch: { controller: { kind: 'linear', kp: [0.0033, 0.0033, 0.0058], ki: [1.66e-5, 1.66e-5, 2.93e-5], lambda: 100 + (n % 40) } } }));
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
