// Live results: the metrics table (with change from the previous run) and
// the plot grid (current run, previous run as a ghost, pinned runs).

import type { App, Pin } from '../app';
import type { CompactRun, Metrics, SettingsCatalog } from '../api/types';
import { Chart, type ChartSpec, type SeriesStyle } from '../plots/chart';
import { PLOTS, palette, type PlotDef, type Palette } from '../plots/defs';
import type { CertifyReport } from '../api/certify';
import { alignTables, column, flagSpans, minMaxIndices, phaseBands, pick, type Table } from '../plots/data';
import { fmtNum } from '../state/diff';
import { optionLabel } from '../state/settings';
import { fill, h, setText } from '../ui/dom';

export interface MetricRow {
  key: string;
  label: string;
  unit: string;
  get(m: Metrics): number | boolean | null;
  /** Lower is better (for colouring the change). */
  lowerBetter: boolean;
  /** The figure integrates over the run's ρ window (`metrics.rho_window`), which its label states. */
  windowed?: boolean;
}

const DEG = 180 / Math.PI;

export const METRIC_ROWS: MetricRow[] = [
  { key: 'rho', label: 'ρ = ∫|e_ω| dt (2.75)', unit: 'rad', get: (m) => m.rho_rad, lowerBetter: true, windowed: true },
  { key: 'rho_rms', label: 'RMS ρ (4.49)', unit: 'rad/√s', get: (m) => m.rho_rms, lowerBetter: true, windowed: true },
  { key: 'theta_max', label: 'Θ max (2.70)', unit: 'deg', get: (m) => m.theta_max_rad * DEG, lowerBetter: true },
  { key: 'e_max', label: 'max |e_ω|', unit: 'rad/s', get: (m) => m.e_omega_max_rad_s, lowerBetter: true },
  { key: 'alt_lost', label: 'altitude lost', unit: 'm', get: (m) => m.altitude_lost_m, lowerBetter: true },
  { key: 'min_alt', label: 'lowest altitude', unit: 'm', get: (m) => m.min_altitude_m, lowerBetter: false },
  {
    key: 'settle',
    label: 'settle time (DR-2)',
    unit: 's',
    get: (m) => m.maneuvers[0]?.settle_time_s ?? null,
    lowerBetter: true,
  },
  {
    key: 'sat',
    label: 'motor saturation (sum)',
    unit: 's',
    get: (m) => m.motor_saturated_s.reduce((a, b) => a + b, 0),
    lowerBetter: true,
  },
  // Time each axis of the applied wrench missed the command (rotor limits), Metrics.axis_saturated_s; the
  // server always sends it (a run stored before the figure existed reads zeros there).
  ...(['f', 'τ1', 'τ2', 'τ3'] as const).map(
    (axis, i): MetricRow => ({
      key: `sat_axis_${i}`,
      label: `axis saturation ${axis}`,
      unit: 's',
      get: (m) => m.axis_saturated_s?.[i] ?? 0,
      lowerBetter: true,
    }),
  ),
  { key: 'crash', label: 'crash', unit: '', get: (m) => m.crashed, lowerBetter: true },
];

/** A metric row's label for a run: the ρ rows name the window they integrate over (its label from GET /api/settings). */
export function metricLabel(row: MetricRow, m: Metrics, cat: SettingsCatalog | null): string {
  const w = m.rho_window;
  return row.windowed && w ? `${row.label}, over ${optionLabel(cat, 'metrics', 'rho_window', w)}` : row.label;
}

export function showMetric(v: number | boolean | null): string {
  if (v === null) return 'never';
  if (typeof v === 'boolean') return v ? 'yes' : 'no';
  return fmtNum(v, 4);
}

/** The change from `before` to `after` as text and a better/worse class. */
export function metricChange(row: MetricRow, before: Metrics | null, after: Metrics): { text: string; cls: string } {
  if (!before) return { text: '', cls: '' };
  const a = row.get(before);
  const b = row.get(after);
  if (typeof a === 'boolean' || typeof b === 'boolean') {
    return a === b ? { text: '=', cls: 'same' } : { text: b ? 'now crashes' : 'no longer crashes', cls: b ? 'worse' : 'better' };
  }
  if (a === null || b === null) return a === b ? { text: '=', cls: 'same' } : { text: b === null ? 'no settle' : 'settles', cls: '' };
  const d = b - a;
  if (Math.abs(d) <= 1e-12 * Math.max(1, Math.abs(a))) return { text: '=', cls: 'same' };
  const pct = a !== 0 ? ` (${d > 0 ? '+' : ''}${((d / Math.abs(a)) * 100).toFixed(1)} %)` : '';
  const better = row.lowerBetter ? d < 0 : d > 0;
  return { text: `${d > 0 ? '+' : ''}${fmtNum(d, 3)}${pct}`, cls: better ? 'better' : 'worse' };
}

/** Longest a run's plots wait for the same edit's certificate verdict, ms. */
export const VERDICT_WAIT_MS = 40;

/** Samples per run drawn per plot; longer runs (e.g. a full-rate POST /api/simulate) are decimated keeping extremes. */
export const MAX_DRAWN = 4000;

function runTable(def: PlotDef, run: CompactRun, overlayOnly: boolean): Table {
  const series = overlayOnly ? def.series.filter((s) => s.overlay) : def.series;
  const t = column(run, 't_s');
  let ys = series.map((s) => {
    const c = column(run, s.col);
    const k = s.scale;
    return k ? Array.from(c, (v) => v * k) : c;
  });
  if (t.length <= MAX_DRAWN) return { x: t, ys };
  const idx = minMaxIndices(ys, t.length, MAX_DRAWN);
  ys = ys.map((c) => pick(c, idx));
  return { x: pick(t, idx), ys };
}

/** The certificate's curve for a plot (server-sampled, on the run's time axis), when certified. */
export function boundTable(def: PlotDef, cert: CertifyReport | null): Table | null {
  const env = cert?.certified ? cert.envelope : null;
  if (!def.bound || !env) return null;
  const k = def.bound.scale ?? 1;
  return { x: env.t_s, ys: [env[def.bound.key].map((v) => v * k)] };
}

function specFor(def: PlotDef, pal: Palette, ghost: boolean, pins: Pin[], bound: boolean): ChartSpec {
  const series: SeriesStyle[] = def.series.map((s) => ({
    label: s.label,
    stroke: pal[s.color],
    ...(s.dash ? { dash: s.dash } : {}),
  }));
  if (bound && def.bound) series.push({ label: def.bound.label, stroke: pal.bound, width: 2, dash: [2, 3] });
  const overlays = def.series.filter((s) => s.overlay);
  if (ghost) for (const s of overlays) series.push({ label: `${s.label} (previous)`, stroke: pal.ghost, width: 1, dash: [3, 3] });
  pins.forEach((p, i) => {
    const color = pal.pins[i % pal.pins.length]!;
    for (const s of overlays) series.push({ label: `${s.label} [${p.label}]`, stroke: color, width: 1, dash: i % 2 ? [8, 3] : [] });
  });
  return { title: def.title, unit: def.unit, series, text: pal.text, grid: pal.grid, legendCount: def.series.length + (bound && def.bound ? 1 : 0) };
}

export class ResultsView {
  readonly el: HTMLElement;
  readonly metricsSection: HTMLElement;
  private metricsEl: HTMLElement;
  private grid: HTMLElement;
  private charts = new Map<string, Chart>();
  private key: HTMLElement;
  private app: App;
  /** Plots skipped while off screen; each is drawn when it scrolls into view. */
  private stale = new Set<string>();
  showGhost = true;

  constructor(app: App) {
    this.app = app;
    this.metricsEl = h('div.metrics', { 'aria-live': 'polite' });
    const ghostBox = h('input', { type: 'checkbox', id: 'ghost-toggle', checked: true });
    ghostBox.addEventListener('change', () => {
      this.showGhost = ghostBox.checked;
      this.render();
    });
    this.grid = h('div.plots', { id: 'plots' });
    this.key = h('div.overlay-key', { id: 'overlay-key', 'aria-live': 'polite' });
    this.metricsSection = h(
      'section.results',
      { 'aria-label': 'Metrics' },
      h('h2', {}, 'Metrics ', h('small.sim-label', {}, 'simulation results — computed, not measured')),
      this.metricsEl,
    );
    this.el = h(
      'section.plots-section',
      { 'aria-label': 'Plots' },
      h('h2', {}, 'Plots ', h('small.sim-label', {}, 'simulated telemetry')),
      h(
        'div.plot-tools',
        {},
        h('label', { for: 'ghost-toggle' }, ghostBox, ' show previous run as a ghost'),
        h('button', { type: 'button', onclick: () => app.group.resetZoom(), title: 'or double-click a plot' }, 'Reset zoom'),
        h('span.hint', {}, 'Drag on a plot to zoom (all plots follow); click to set the time; phase bands: climb, maneuver, DR-1, DR-2.'),
      ),
      this.key,
      this.grid,
    );
    // Live results are drawn at most once per frame: a burst while dragging
    // costs one redraw, of the newest run.
    // The verdict first: after a discrete edit (not a drag) whose
    // certificate is still on its way, the run's plots wait for it — at
    // most VERDICT_WAIT_MS — so the badge is drawn in a light frame and the
    // plots in the next one (docs/web.md, "Live certificate badge").
    app.ev.on('run', () => {
      const cert = app.certClient;
      if (cert?.verdictPending && !app.store.inGesture) this.renderAfterVerdict();
      else this.scheduleRender();
    });
    // A new certificate redraws only the plots that show its curves, in the
    // next frame (the badge beside the gains is shown first); a run and a
    // certificate arriving for the same edit share that frame's redraw.
    // The curves follow one frame after the badge, so the frame that shows
    // the badge's verdict does not also rasterise the plots.
    const redrawBounds = () => requestAnimationFrame(() => this.scheduleRender(PLOTS.filter((p) => p.bound).map((p) => p.id)));
    app.ev.on('cert', redrawBounds);
    app.ev.on('certError', redrawBounds);
    app.ev.on('pins', () => this.render());
    app.ev.on('theme', () => {
      for (const c of this.charts.values()) c.destroy();
      this.charts.clear();
      this.render();
    });
  }

  private verdictTimer: ReturnType<typeof setTimeout> | undefined;
  private verdictOff: (() => void) | null = null;

  /** Schedules the full redraw once the pending certificate answer has arrived (or after VERDICT_WAIT_MS). */
  private renderAfterVerdict(): void {
    if (this.verdictOff) return;
    const go = () => {
      clearTimeout(this.verdictTimer);
      this.verdictOff?.();
      this.verdictOff = null;
      requestAnimationFrame(() => this.scheduleRender());
    };
    const offA = this.app.ev.on('cert', go);
    const offB = this.app.ev.on('certError', go);
    this.verdictOff = () => {
      offA();
      offB();
    };
    this.verdictTimer = setTimeout(go, VERDICT_WAIT_MS);
  }

  private frame = 0;
  /** What the next frame redraws: everything (null) or these plots. */
  private pendingPlots: Set<string> | null = new Set();

  /** Redraws in the next animation frame: everything, or only the plots `only` (merged with what is pending). */
  private scheduleRender(only?: string[]): void {
    if (!only) this.pendingPlots = null;
    else if (this.pendingPlots) for (const id of only) this.pendingPlots.add(id);
    if (this.frame) return;
    this.frame = requestAnimationFrame(() => {
      this.frame = 0;
      const plots = this.pendingPlots;
      this.pendingPlots = new Set();
      this.render(plots ? [...plots] : undefined);
    });
  }

  /**
   * Draws the metrics and the plots (`only`: those plots). A plot off screen
   * is not prepared or drawn, only marked stale, unless `force`: dragging a
   * gain redraws the two or three plots in view, not all nine.
   */
  render(only?: string[], force = false): void {
    const run = this.app.run;
    if (!run) return;
    if (!only) this.renderMetrics(run);
    const pal = palette(this.app.dark);
    const ghost = this.showGhost && this.app.prev ? this.app.prev : null;
    const pins = this.app.pins;
    const bands = phaseBands(run.phases);
    fill(
      this.key,
      ghost ? h('span', {}, h('span.swatch.dashed', { style: `border-color:${pal.ghost}`, 'aria-hidden': 'true' }), ' previous run') : null,
      this.app.cert?.envelope && this.app.cert.certified
        ? h('span.bound-key', {}, h('span.swatch.dashed', { style: `border-color:${pal.bound}`, 'aria-hidden': 'true' }), ` ${this.app.cert.envelope.label} from the run's |e_ω|, Θ at t0 = ${fmtNum(this.app.cert.t0_s, 4)} s: a bound for the error dynamics (2.21)–(2.22), not a simulation`)
        : null,
      ...pins.map((p, i) => h('span', {}, h('span.swatch', { style: `background:${pal.pins[i % pal.pins.length]}`, 'aria-hidden': 'true' }), ` ${p.label} (pinned)`)),
    );
    const t = column(run, 't_s');
    const cert = this.app.cert;
    for (const def of PLOTS) {
      if (only && !only.includes(def.id)) continue;
      let chart = this.charts.get(def.id);
      if (chart && !chart.onScreen && !force) {
        this.stale.add(def.id);
        continue;
      }
      this.stale.delete(def.id);
      const bound = boundTable(def, cert);
      const spec = specFor(def, pal, ghost !== null, pins, bound !== null);
      if (!chart) {
        chart = new Chart(this.grid, spec, this.app.group);
        chart.el.dataset.plot = def.id;
        chart.onShow = () => {
          if (this.stale.has(def.id)) this.render([def.id], true);
        };
        this.charts.set(def.id, chart);
      } else chart.setSpec(spec);
      chart.setDecor({
        bands,
        bandColors: pal.phase,
        ...(def.ground ? { ground: pal.ground } : {}),
        ...(def.saturation
          ? {
              flags: [1, 2, 3, 4].map((i) => ({
                label: `rotor ${i} saturated`,
                color: pal[`r${i}` as 'r1'],
                spans: flagSpans(t, column(run, `rotor${i}_saturated`)),
              })),
            }
          : {}),
      });
      const tables = [runTable(def, run, false)];
      if (bound) tables.push(bound);
      if (ghost) tables.push(runTable(def, ghost, true));
      for (const p of pins) tables.push(runTable(def, p.run, true));
      chart.setData(alignTables(tables));
    }
  }

  /** The metrics table, built once; each run updates its cells in place (no relayout of the panel). */
  private metricCells: { head: HTMLElement; value: HTMLElement; delta: HTMLElement }[] = [];
  private metricCaption: HTMLElement | null = null;
  private warnList: HTMLElement | null = null;
  private warnText = '';

  private renderMetrics(run: CompactRun): void {
    const m = run.metrics;
    const prev = this.app.prev?.metrics ?? null;
    if (!this.metricCaption || !this.warnList) {
      this.metricCells = [];
      const rows = METRIC_ROWS.map((r) => {
        const head = h('th', { scope: 'row' }, r.label);
        const value = h('td.num', {});
        const delta = h('td.delta.none', {});
        this.metricCells.push({ head, value, delta });
        return h('tr', { 'data-metric': r.key }, head, value, h('td.unit', {}, r.unit), delta);
      });
      this.metricCaption = h('caption', {});
      this.warnList = h('ul.warnings', { 'aria-label': 'warnings from the run' });
      fill(
        this.metricsEl,
        h(
          'table.metrics-table',
          {},
          this.metricCaption,
          h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'metric'), h('th', { scope: 'col' }, 'value'), h('th', { scope: 'col' }, 'unit'), h('th', { scope: 'col' }, 'change from previous run'))),
          h('tbody', {}, rows),
        ),
        this.warnList,
      );
    }
    METRIC_ROWS.forEach((r, i) => {
      const cells = this.metricCells[i];
      if (!cells) return;
      const ch = metricChange(r, prev, m);
      setText(cells.head, metricLabel(r, m, this.app.settings));
      setText(cells.value, showMetric(r.get(m)));
      const judged = ch.cls === 'better' || ch.cls === 'worse';
      const cls = `delta ${ch.cls || 'none'}`;
      if (cells.delta.className !== cls) cells.delta.className = cls;
      const title = judged ? `${ch.cls} than the previous run` : '';
      if ((cells.delta.getAttribute('title') ?? '') !== title) {
        if (title) cells.delta.setAttribute('title', title);
        else cells.delta.removeAttribute('title');
      }
      const sr = judged ? ` (${ch.cls})` : '';
      if (cells.delta.textContent !== ch.text + sr) fill(cells.delta, ch.text, judged ? h('span.sr-only', {}, sr) : null);
    });
    const exit = run.exit === 'completed' ? 'completed' : run.exit === 'crashed' ? `crashed at t = ${fmtNum(run.crash?.t_s ?? NaN)} s` : 'diverged';
    setText(this.metricCaption, `Run (simulation): ${exit}; ${fmtNum(m.duration_s)} s simulated`);
    // The truth's deviations from the nominal vehicle (the run's `truth`), then the warnings.
    const truth = run.truth ?? [];
    const warnText = JSON.stringify([truth, run.warnings]);
    if (warnText !== this.warnText) {
      this.warnText = warnText;
      fill(
        this.warnList,
        ...truth.map((d) =>
          h(
            'li.truth',
            { 'data-truth': d.setting },
            `truth ≠ nominal: ${d.label} = ${JSON.stringify(d.value)}${d.unit ? ` ${d.unit}` : ''} (nominal ${JSON.stringify(d.nominal)})${d.applied ? '' : ' — ignored by this actuator model'}`,
          ),
        ),
        ...run.warnings.map((w) => h('li', {}, w)),
      );
    }
  }

  /** The chart for a plot id (tests and the 3D link), with the latest run drawn even if off screen. */
  chart(id: string): Chart | undefined {
    if (this.stale.has(id)) this.render([id], true);
    const c = this.charts.get(id);
    c?.sync();
    return c;
  }
}
