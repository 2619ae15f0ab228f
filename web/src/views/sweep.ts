// Sweep page: start the Chapter 3 gain optimizer over a grid as a server job
// (POST /api/sweeps) on the current configuration, follow its progress
// (rate, ETA) over the events WebSocket, then plot ρ_bound (a bound) and
// ρ_sim (a simulation) against ρ3/ρ2 and ρ1/ρ2: a 3D point cloud (three.js,
// lazy chunk) and a top view colour map, as the seed's Figs. 3.1–3.2.
// Clicking a point in the top view loads its gains into the editor.

import type { App } from '../app';
import { toApiError } from '../api/http';
import { followSweep, sweepsApi, type GridInfo } from '../api/sweeps';
import type { Sweep3D } from '../three/sweep3d';
import {
  SHARDS,
  applyEvent,
  applyGains,
  chapter3Lines,
  describePoint,
  isFinal,
  metricLabel,
  nearest,
  progressText,
  shardSize,
  topView,
  type Metric,
  type SweepJob,
  type SweepPoint,
  type SweepSummary,
  type TopView,
} from '../state/sweep';
import { h, nextId } from '../ui/dom';
import { asText, optionLabel, sectionSettings } from '../state/settings';

const BOUND_COLOR = '#E69F00';
const SIM_COLOR = '#0072B2';

export class SweepPanel {
  /** The editor tab: grid, shard, simulate, start/cancel, progress. */
  readonly el: HTMLElement;
  /** The plots (output column), hidden until a sweep has been started. */
  readonly plotsEl: HTMLElement;
  private app: App;
  private grids: GridInfo[] = [];
  private gridSel: HTMLSelectElement;
  private shardSel: HTMLSelectElement;
  private simBox: HTMLInputElement;
  private nominalBox: HTMLInputElement;
  private forceBox: HTMLInputElement;
  private startBtn: HTMLButtonElement;
  private cancelBtn: HTMLButtonElement;
  private progressOut: HTMLOutputElement;
  private bar: HTMLProgressElement;
  private msg: HTMLElement;
  /** The ρ window of the configuration the current job flies (its catalogue label), when this page started it. */
  private simWindow: string | undefined;
  private links: HTMLElement;
  private summaryEl: HTMLElement;
  private pointEl: HTMLElement;
  private metricSel: HTMLSelectElement;
  private canvas: HTMLCanvasElement;
  private legendBar: HTMLElement;
  private box3d: HTMLElement;
  private scene: Sweep3D | null = null;
  private loading3d: Promise<void> | null = null;
  private follow: { close: () => void } | null = null;
  job: SweepJob | null = null;
  points: SweepPoint[] = [];
  private view: TopView | null = null;
  private bestIndex: number | null = null;

  constructor(app: App) {
    this.app = app;
    const gid = nextId('sweep-grid');
    const sid = nextId('sweep-shard');
    const simId = nextId('sweep-sim');
    this.gridSel = h('select', { id: gid, 'data-field': 'sweep.grid' }, h('option', { value: 'table-3-1' }, 'table-3-1'));
    this.shardSel = h('select', { id: sid, 'data-field': 'sweep.shard' }, SHARDS.map((s) => h('option', { value: s.value }, s.label)));
    this.simBox = h('input', { id: simId, type: 'checkbox', checked: true });
    const nomId = nextId('sweep-nominal');
    const forceId = nextId('sweep-force');
    this.nominalBox = h('input', { id: nomId, type: 'checkbox', 'data-field': 'sweep.also_nominal' });
    this.forceBox = h('input', { id: forceId, type: 'checkbox', 'data-field': 'sweep.force_plant_mismatch' });
    this.startBtn = h('button', { type: 'button', id: 'sweep-start' }, 'Start sweep');
    this.cancelBtn = h('button', { type: 'button', id: 'sweep-cancel', disabled: true }, 'Cancel');
    this.progressOut = h('output', { id: 'sweep-progress', 'aria-live': 'polite' }, 'No sweep yet.');
    this.bar = h('progress', { id: 'sweep-bar', max: 1, value: 0, 'aria-label': 'Sweep progress' });
    this.msg = h('div.notice', { id: 'sweep-msg', role: 'status' });
    this.links = h('div.row', { id: 'sweep-links' });
    this.summaryEl = h('div', { id: 'sweep-summary' });
    this.startBtn.addEventListener('click', () => void this.start());
    this.cancelBtn.addEventListener('click', () => void this.cancel());
    for (const s of [this.gridSel, this.shardSel]) s.addEventListener('change', () => this.updateHint());
    this.el = h(
      'section.panel',
      { 'aria-label': 'Gain sweep' },
      h('p.hint', {}, 'The Chapter 3 gain optimizer (3.8) at every point of a grid, on the server. ρ_bound is a bound (3.2); ρ_sim, with "fly every solution", is a simulation (2.75) of the current configuration with the point\'s gains.'),
      h('label', { for: gid }, 'grid'),
      this.gridSel,
      h('label', { for: sid }, 'part of the grid'),
      this.shardSel,
      h('div.row', {}, this.simBox, h('label', { for: simId }, 'fly every solution (ρ_sim, rotor plant)')),
      h('div.row', {}, this.nominalBox, h('label', { for: nomId }, 'also fly the nominal plant (ideal actuator)')),
      h('div.row', {}, this.forceBox, h('label', { for: forceId }, "run although the maneuver does not match the grid's plant")),
      h('p.hint', { id: 'sweep-size' }),
      h('div.row', {}, this.startBtn, this.cancelBtn),
      this.bar,
      this.progressOut,
      this.msg,
      this.summaryEl,
      this.links,
    );

    const mid = nextId('sweep-metric');
    this.metricSel = h(
      'select',
      { id: mid },
      h('option', { value: 'bound' }, 'ρ_bound (bound)'),
      h('option', { value: 'sim' }, 'ρ_sim (simulation)'),
    );
    this.metricSel.addEventListener('change', () => this.drawTop());
    this.canvas = h('canvas', {
      id: 'sweep-top',
      width: 640,
      height: 400,
      role: 'img',
      'aria-label': 'Top view: ρ3/ρ2 against ρ1/ρ2, colour = the chosen ρ; click a point to load its gains',
    });
    this.canvas.addEventListener('click', (e) => this.click(e));
    this.legendBar = h('div.sweep-legend', { id: 'sweep-colorbar' });
    this.box3d = h('div.three-box', { id: 'sweep-3d' });
    this.pointEl = h('p', { id: 'sweep-point', 'aria-live': 'polite' }, 'Click a point of the top view to load its gains into the editor.');
    const best = h('button', { type: 'button', id: 'sweep-load-best' }, 'Load the best point');
    best.addEventListener('click', () => {
      const p = this.points.find((x) => x.index === this.bestIndex);
      if (p) this.load(p);
    });
    this.plotsEl = h(
      'section.sweep-plots',
      { id: 'sweep-plots', 'aria-label': 'Sweep results', hidden: true },
      h('h2', {}, 'Sweep: ρ_bound (bound) and ρ_sim (simulation) against ρ3/ρ2 and ρ1/ρ2'),
      h(
        'p.legend',
        {},
        h('span', { style: `color:${BOUND_COLOR}` }, '● ρ_bound — a bound (3.2)'),
        ' ',
        h('span', { style: `color:${SIM_COLOR}` }, '● ρ_sim — a simulation (2.75)'),
        ' · x: ρ3/ρ2 (1/s), depth: ρ1/ρ2, height: ρ (rad)',
      ),
      this.box3d,
      h('h3', {}, 'Top view'),
      h('div.row', {}, h('label', { for: mid }, 'colour'), this.metricSel, best),
      this.canvas,
      this.legendBar,
      this.pointEl,
    );
    this.updateHint();
  }

  /** Loads the grid list (once). */
  async render(): Promise<void> {
    try {
      this.grids = await sweepsApi.grids();
    } catch {
      return;
    }
    this.gridSel.replaceChildren(...this.grids.map((g) => h('option', { value: g.name, title: g.description }, `${g.name} (${g.points.toLocaleString('en-US')} points)`)));
    this.updateHint();
  }

  private updateHint(): void {
    const g = this.grids.find((x) => x.name === this.gridSel.value);
    const hint = this.el.querySelector('#sweep-size');
    if (!hint) return;
    hint.textContent = g
      ? `${shardSize(g.points, this.shardSel.value).toLocaleString('en-US')} sub-problems. ${g.description}`
      : '';
  }

  private async start(): Promise<void> {
    this.msg.textContent = '';
    this.startBtn.disabled = true;
    try {
      const simulate = this.simBox.checked;
      const cfg = this.app.store.config;
      const cat = this.app.settings;
      const byDefault = cat ? sectionSettings(cat, 'metrics').find((x) => x.name === 'rho_window')?.default : undefined;
      const window = asText(cfg.metrics?.rho_window ?? byDefault);
      this.simWindow = simulate ? optionLabel(cat, 'metrics', 'rho_window', window) : undefined;
      const job = await sweepsApi.create({
        grid: this.gridSel.value,
        shard: this.shardSel.value,
        simulate,
        ...(simulate ? { maneuver: this.app.store.config, plant: 'rotor', also_nominal: this.nominalBox.checked } : {}),
        ...(this.forceBox.checked ? { force_plant_mismatch: true } : {}),
      });
      this.setJob(job);
    } catch (e) {
      const err = toApiError(e);
      this.msg.textContent = `The server refused the sweep${err.field ? ` (field ${err.field})` : ''}: ${err.message}`;
      this.startBtn.disabled = false;
    }
  }

  private async cancel(): Promise<void> {
    if (!this.job) return;
    try {
      this.setJob(await sweepsApi.cancel(this.job.id));
    } catch (e) {
      this.msg.textContent = toApiError(e).message;
    }
  }

  private setJob(job: SweepJob): void {
    this.job = job;
    this.plotsEl.hidden = false;
    this.points = [];
    this.renderProgress();
    this.follow?.close();
    if (isFinal(job.status)) {
      void this.finish();
      return;
    }
    this.follow = followSweep(
      job.id,
      (ev) => {
        if (!this.job) return;
        const was = this.job.status;
        this.job = applyEvent(this.job, ev);
        this.renderProgress();
        if (!isFinal(was) && isFinal(this.job.status)) void this.finish();
      },
      () => {
        // The socket ends with the job; if it dropped early, ask once.
        if (this.job && !isFinal(this.job.status)) {
          void sweepsApi.get(this.job.id).then((j) => {
            this.job = j;
            this.renderProgress();
            if (isFinal(j.status)) void this.finish();
            else this.setJob(j);
          });
        }
      },
    );
  }

  private renderProgress(): void {
    const j = this.job;
    if (!j) return;
    this.progressOut.textContent = `Sweep ${j.id}: ${progressText(j)}`;
    this.progressOut.dataset.status = j.status;
    this.bar.max = Math.max(1, j.progress.total);
    this.bar.value = j.progress.done;
    const running = !isFinal(j.status);
    this.startBtn.disabled = running;
    this.cancelBtn.disabled = !running;
    if (j.error) this.msg.textContent = `The sweep failed: ${j.error}`;
  }

  /** The summary as the server sends it: best point, grid edge, extensions,
   *  plant check, rank correlations and the assumptions list. */
  private renderSummary(s: SweepSummary | null): void {
    if (!s) {
      this.summaryEl.replaceChildren();
      return;
    }
    const c = chapter3Lines(s);
    const table = h(
      'table.assumptions',
      { id: 'sweep-assumptions' },
      h('caption', {}, 'Assumptions: constants the seed does not give'),
      h('thead', {}, h('tr', {}, ['field', 'symbol', 'value', 'source'].map((t) => h('th', { scope: 'col' }, t)))),
      h('tbody', {}, c.assumptions.map((row) => h('tr', {}, row.map((cell) => h('td', {}, cell))))),
    );
    this.summaryEl.replaceChildren(
      h('p', { id: 'sweep-best' }, c.best),
      ...(c.edge ? [h('p.notice', { id: 'sweep-edge', role: 'note' }, c.edge)] : []),
      ...c.extension.map((l) => h('p.extension', {}, l)),
      h('p', { id: 'sweep-plant-check' }, c.plant),
      ...c.correlations.map((l) => h('p.spearman', {}, l)),
      table,
    );
  }

  private async finish(): Promise<void> {
    const j = this.job;
    if (!j) return;
    this.renderProgress();
    this.links.replaceChildren(
      h('a', { href: sweepsApi.csvUrl(j.id), download: `sweep-${j.id}.csv`, id: 'sweep-csv' }, 'results.csv'),
      h('a', { href: sweepsApi.parquetUrl(j.id), download: `sweep-${j.id}.parquet`, id: 'sweep-parquet' }, 'results.parquet'),
    );
    this.renderSummary(j.summary ?? null);
    try {
      const p = await sweepsApi.points(j.id, 4000);
      this.points = p.points;
      this.bestIndex = p.best_index ?? null;
      this.metricSel.value = p.simulated ? this.metricSel.value : 'bound';
      (this.metricSel.querySelector('option[value="sim"]') as HTMLOptionElement).disabled = !p.simulated;
      this.plotsEl.dataset.points = String(p.points.length);
      this.drawTop();
      await this.ensure3d();
      this.scene?.setPoints(this.points);
    } catch (e) {
      this.msg.textContent = toApiError(e).message;
    }
  }

  private ensure3d(): Promise<void> {
    this.loading3d ??= import('../three/sweep3d').then(({ Sweep3D }) => {
      const dark = this.app.dark;
      this.scene = new Sweep3D(this.box3d, {
        background: dark ? '#15171a' : '#f4f5f7',
        grid: dark ? '#3a3f46' : '#c4c8ce',
        bound: BOUND_COLOR,
        sim: SIM_COLOR,
      });
    });
    return this.loading3d;
  }

  /** The 3D scene, once loaded (the e2e test reads its counters). */
  get scene3d(): Sweep3D | null {
    return this.scene;
  }

  private metric(): Metric {
    return this.metricSel.value === 'sim' ? 'sim' : 'bound';
  }

  private drawTop(): void {
    const c = this.canvas;
    const ctx = c.getContext('2d');
    if (!ctx) return;
    const w = c.width;
    const hgt = c.height;
    const dark = this.app.dark;
    ctx.fillStyle = dark ? '#15171a' : '#ffffff';
    ctx.fillRect(0, 0, w, hgt);
    const m = this.metric();
    this.view = topView(this.points, m, w, hgt, 48);
    const v = this.view;
    ctx.fillStyle = dark ? '#d9d9d9' : '#333333';
    ctx.strokeStyle = dark ? '#3a3f46' : '#c4c8ce';
    ctx.font = '12px system-ui, sans-serif';
    ctx.strokeRect(48, 48, w - 96, hgt - 96);
    ctx.fillText('ρ3/ρ2, 1/s →', w / 2 - 30, hgt - 12);
    ctx.save();
    ctx.translate(14, hgt / 2 + 30);
    ctx.rotate(-Math.PI / 2);
    ctx.fillText('ρ1/ρ2 →', 0, 0);
    ctx.restore();
    if (!v) {
      ctx.fillText('no optimal points', w / 2 - 50, hgt / 2);
      this.legendBar.textContent = '';
      return;
    }
    ctx.fillText(v.x.min.toPrecision(3), 48, hgt - 30);
    ctx.fillText(v.x.max.toPrecision(3), w - 80, hgt - 30);
    ctx.fillText(v.y.min.toPrecision(3), 4, hgt - 50);
    ctx.fillText(v.y.max.toPrecision(3), 4, 58);
    for (const p of v.points) {
      ctx.fillStyle = p.color;
      ctx.fillRect(p.x - 2, p.y - 2, 5, 5);
      if (p.point.index === this.bestIndex) {
        ctx.strokeStyle = dark ? '#ffffff' : '#000000';
        ctx.strokeRect(p.x - 5, p.y - 5, 11, 11);
      }
    }
    const e = v.value;
    this.legendBar.textContent = e
      ? `colour: ${metricLabel(m, this.simWindow)} from ${e.min.toPrecision(3)} (purple) to ${e.max.toPrecision(3)} (yellow); the square marks the best point (smallest f0); ${v.points.length} points`
      : `colour: ${metricLabel(m, this.simWindow)} — no values`;
  }

  /** Where point `index` is drawn in the top view, in CSS pixels from the canvas's corner (for tests). */
  pointPosition(index: number): { x: number; y: number } | null {
    const p = this.view?.points.find((q) => q.point.index === index);
    if (!p) return null;
    const r = this.canvas.getBoundingClientRect();
    return { x: (p.x / this.canvas.width) * r.width, y: (p.y / this.canvas.height) * r.height };
  }

  private click(e: MouseEvent): void {
    if (!this.view) return;
    const r = this.canvas.getBoundingClientRect();
    const x = ((e.clientX - r.left) / r.width) * this.canvas.width;
    const y = ((e.clientY - r.top) / r.height) * this.canvas.height;
    const hit = nearest(this.view.points, x, y, 10);
    if (hit) this.load(hit.point);
  }

  /** Loads a point's gains (K_P, K_I, λ and ω_max) into the editor: one undo step. */
  load(p: SweepPoint): void {
    let ok = false;
    this.app.store.update((d) => (ok = applyGains(d, p.gains)), { label: `gains of sweep point ${p.index}` });
    this.pointEl.textContent = ok
      ? `Loaded into the editor: ${describePoint(p)}. γ is a certificate parameter, not a controller gain.`
      : `Grid point ${p.index} has no K_P.`;
    this.pointEl.dataset.index = String(p.index);
  }
}
