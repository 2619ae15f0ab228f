// Compare: pin runs, overlay them on every plot (results.ts draws them), a
// side-by-side metrics table, and one shareable link for all pins.

import type { App } from '../app';
import { api, toApiError } from '../api/http';
import { fromFullRun } from '../plots/data';
import { palette } from '../plots/defs';
import { diffConfigs, showValue } from '../state/diff';
import { clone } from '../state/patch';
import { optionLabel, runSetting } from '../state/settings';
import { permalink } from '../state/codec';
import { fill, h } from '../ui/dom';
import { OnScreen } from '../ui/visible';
import { METRIC_ROWS, metricLabel, showMetric } from './results';
import { BakeoffJob, bakeoffRows, buildRequest, distributionPlot, isMonteCarlo, monteCarloRows, type JobState } from '../state/bakeoff';
import type { BakeOff, CompareLimits, JsonObject, MonteCarlo } from '../api/types';

export class ComparePanel {
  readonly el: HTMLElement;
  private app: App;
  private msg: HTMLElement;
  private bake: HTMLElement;
  private bakeOut: HTMLElement;
  private job = new BakeoffJob();
  private chosen = new Set<string>(['linear']);
  private runs = 2;
  private seed = 1;
  private plant = '';
  private sensors = '';
  /** Monte Carlo truth vehicles (0: the seeded bake-off on the editor's truth). */
  private randomize = 0;
  private uncertainty = '';
  private screen: OnScreen;
  /** A run arrived while the panel was off screen. */
  private stale = false;
  /** The bake-off form lists the controllers (GET /api/controllers had answered when it was built). */
  private formReady = false;

  constructor(app: App) {
    this.app = app;
    this.msg = h('div.notice', { id: 'compare-msg', role: 'status' });
    this.bakeOut = h('div.bakeoff-out', { id: 'bakeoff-out', 'aria-live': 'polite' });
    this.bake = h('div.bakeoff', { id: 'bakeoff' });
    this.el = h('section.compare', { 'aria-label': 'Compare pinned runs', id: 'compare-panel' });
    this.job.onChange = (s) => this.renderJob(s);
    app.ev.on('pins', () => this.render());
    // The bake-off form needs the controllers and the limits (GET /api/settings).
    app.ev.on('catalog', () => {
      if (!this.formReady) this.render();
    });
    // A new run changes only the "current" column: redrawn when the panel
    // is in view (the bake-off form keeps what the user is typing).
    this.screen = new OnScreen(this.el, () => {
      if (this.stale) this.render();
    });
    app.ev.on('run', () => {
      const pin = this.el.querySelector<HTMLButtonElement>('#pin-run');
      if (pin) pin.disabled = !app.run;
      // Redrawn now only if what it shows depends on the run (pins) or was
      // drawn before the controller list arrived; else when next in view.
      if (!this.screen.visible) this.stale = true;
      else if (!pin || app.pins.length || !this.formReady) this.render();
    });
  }

  /** The bake-off form: controllers, runs, seed, plant, sensors, and the action. */
  private renderBakeoffForm(): HTMLElement {
    const limits = this.app.settings?.compare;
    if (!limits) return h('p.hint', {}, 'Loading the bake-off limits…');
    const cfg = this.app.store.config;
    const current = typeof cfg.controller?.kind === 'string' ? cfg.controller.kind : 'linear';
    // Every aerobatic kind (its default gains) and each named alternative set (`kind:set`, GET /api/controllers `gain_sets`).
    const kinds = this.app.controllers
      .filter((c) => c.role === 'aerobatic')
      .flatMap((c) => [c.kind, ...c.gain_sets.filter((g) => g.name !== 'default').map((g) => `${c.kind}:${g.name}`)]);
    const actuator = (cfg.plant?.actuator as JsonObject | undefined)?.kind;
    if (!this.plant) this.plant = typeof actuator === 'string' && limits.plants.includes(actuator) ? actuator : 'rotor';
    const mode = cfg.sensors?.mode;
    if (!this.sensors) this.sensors = typeof mode === 'string' && limits.sensors.includes(mode) ? mode : 'real';
    if (!this.uncertainty) this.uncertainty = limits.uncertainty_sets[0] ?? '';
    const boxes = kinds.map((k) => {
      const id = `bake-ctrl-${k.replace(':', '-')}`;
      const box = h('input', { type: 'checkbox', id, value: k, checked: this.chosen.has(k) });
      box.addEventListener('change', () => {
        if (box.checked) this.chosen.add(k);
        else this.chosen.delete(k);
      });
      return h('label', { for: id }, box, ` ${k}${k === current ? ' (editor gains)' : ''}`);
    });
    // The seed's range is the run's own (GET /api/settings `run`).
    const seedSetting = runSetting(this.app.settings, 'seed');
    const seedRange = seedSetting?.type === 'integer' ? seedSetting : undefined;
    const num = (id: string, label: string, value: number, min: number, max: number, set: (v: number) => void) => {
      const input = h('input', { type: 'number', id, min: String(min), max: String(max), step: '1', value: String(value) });
      input.addEventListener('change', () => set(Number(input.value)));
      return h('label', { for: id }, `${label} `, input);
    };
    const sel = (id: string, label: string, options: readonly string[], value: string, set: (v: string) => void) => {
      const s = h('select', { id }, options.map((o) => h('option', { value: o, selected: o === value }, o)));
      s.addEventListener('change', () => set(s.value));
      return h('label', { for: id }, `${label} `, s);
    };
    return h(
      'fieldset.bakeoff-form',
      {},
      h('legend', {}, 'Bake-off on this maneuver (simulation)'),
      h('div.row', { role: 'group', 'aria-label': `controllers (1 to ${limits.max_controllers}; the first checked is the reference)` }, boxes),
      h(
        'div.row',
        {},
        num('bake-runs', `runs per controller (1–${limits.max_runs})`, this.runs, 1, limits.max_runs, (v) => (this.runs = v)),
        num('bake-seed', 'first seed', this.seed, seedRange?.min ?? 0, seedRange?.max ?? 0, (v) => (this.seed = v)),
        sel('bake-plant', 'plant', limits.plants, this.plant, (v) => (this.plant = v)),
        sel('bake-sensors', 'sensors', limits.sensors, this.sensors, (v) => (this.sensors = v)),
      ),
      h(
        'div.row',
        { title: 'Monte Carlo: every controller flies the same truth vehicles, drawn from the uncertainty set with the first seed (model error against the nominal vehicle the controllers are built from)' },
        num('bake-randomize', `truth vehicles (Monte Carlo; 0 = off, 1–${limits.max_randomize})`, this.randomize, 0, limits.max_randomize, (v) => (this.randomize = v)),
        sel('bake-uncertainty', 'uncertainty set', limits.uncertainty_sets, this.uncertainty, (v) => (this.uncertainty = v)),
      ),
      h('div.row', {}, h('button', { type: 'button', id: 'run-bakeoff', disabled: this.job.state.phase === 'running', onclick: () => void this.runBakeoff(kinds, current, limits) }, 'Run bake-off on this maneuver')),
    );
  }

  private async runBakeoff(kinds: string[], current: string, limits: CompareLimits): Promise<void> {
    const config = clone(this.app.store.config);
    const controllers = kinds.filter((k) => this.chosen.has(k)).map((k) => (k === current ? 'current' : k));
    const built = buildRequest(
      config,
      { controllers, runs: this.runs, seed: this.seed, plant: this.plant, sensors: this.sensors, randomize: this.randomize, uncertainty: this.uncertainty },
      limits,
    );
    await this.job.start(built, (r) => api.compare(r));
  }

  private renderJob(s: JobState): void {
    const btn = this.bake.querySelector<HTMLButtonElement>('#run-bakeoff');
    if (btn) btn.disabled = s.phase === 'running';
    if (s.phase === 'idle') {
      fill(this.bakeOut);
    } else if (s.phase === 'running') {
      fill(
        this.bakeOut,
        h('p.notice', { id: 'bakeoff-progress', role: 'status' }, h('progress', { 'aria-label': 'bake-off running' }), ` running ${s.simulations} simulations on the server…`),
      );
    } else if (s.phase === 'error') {
      fill(this.bakeOut, h('p.err', { id: 'bakeoff-error', role: 'alert' }, s.field ? h('code', {}, s.field) : null, s.field ? ': ' : '', s.message));
    } else if (isMonteCarlo(s.table)) {
      fill(this.bakeOut, ...this.monteCarloTable(s.table, s.elapsedMs));
    } else {
      this.bakeoffTable(s.table, s.elapsedMs);
    }
  }

  /** The Monte Carlo table and the plot of its distributions. */
  private monteCarloTable(t: MonteCarlo, elapsedMs: number): HTMLElement[] {
    const rows = monteCarloRows(t);
    const table = h(
      'table.compare-table.bakeoff-table.montecarlo-table',
      { id: 'montecarlo-table' },
      h(
        'caption',
        {},
        `Monte Carlo (${t.kind} on model truths): ${t.maneuver} on the ${t.plant} plant, ${t.draws} truth vehicles drawn from “${t.uncertainty}” with seed ${t.seed}; ρ over the flights that did not crash; ${fmtMs(elapsedMs)}`,
      ),
      h('thead', {}, h('tr', {}, ['controller', 'gains', `mean ρ (2.75) over ${optionLabel(this.app.settings, 'metrics', 'rho_window', t.rho_window)}, rad`, 'p5', 'p50', 'p95', 'crashes'].map((c) => h('th', { scope: 'col' }, c)))),
      h(
        'tbody',
        {},
        rows.map((r) =>
          h(
            'tr',
            { 'data-controller': r.controller, 'data-best': r.best ? 'true' : null },
            h('th', { scope: 'row' }, r.controller),
            h('td.gains', { title: r.gainsSource }, r.gains),
            h('td.num', {}, r.mean),
            h('td.num', {}, r.p5),
            h('td.num', {}, r.p50),
            h('td.num', {}, r.p95),
            h('td.num', {}, r.crashes),
          ),
        ),
      ),
    );
    return [table, this.distributionSvg(t)];
  }

  /** ρ of every flight per controller: dots, the p5–p95 bar and the median (simulation). */
  private distributionSvg(t: MonteCarlo): HTMLElement {
    const NS = 'http://www.w3.org/2000/svg';
    const g = distributionPlot(t, 640);
    const el = (name: string, attrs: Record<string, string | number>, text?: string): SVGElement => {
      const e = document.createElementNS(NS, name);
      for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
      if (text !== undefined) e.textContent = text;
      return e;
    };
    const svg = el('svg', { viewBox: `0 0 ${g.width} ${g.height}`, width: g.width, height: g.height, role: 'img', id: 'montecarlo-plot', 'aria-label': 'Distribution of ρ per controller over the truth vehicles (simulation)' });
    const axisY = g.height - 18;
    svg.append(el('line', { x1: g.left, x2: g.width - g.right, y1: axisY, y2: axisY, class: 'axis' }));
    for (const tk of g.ticks) {
      svg.append(el('line', { x1: tk.x, x2: tk.x, y1: axisY, y2: axisY + 4, class: 'axis' }));
      svg.append(el('text', { x: tk.x, y: axisY + 14, 'text-anchor': 'middle', class: 'tick' }, tk.label));
    }
    svg.append(el('text', { x: g.width - g.right, y: 10, 'text-anchor': 'end', class: 'tick' }, 'ρ (2.75), rad — simulation'));
    for (const s of g.strips) {
      const row = el('g', { 'data-controller': s.controller });
      row.append(el('text', { x: g.left - 8, y: s.y + 4, 'text-anchor': 'end', class: 'tick' }, s.crashes ? `${s.controller} (${s.crashes} crashed)` : s.controller));
      if (s.p5 !== undefined && s.p95 !== undefined && s.p50 !== undefined) {
        row.append(el('line', { x1: s.p5, x2: s.p95, y1: s.y, y2: s.y, class: 'mc-range', 'stroke-width': 6, 'stroke-opacity': 0.3, stroke: 'currentColor' }));
        row.append(el('line', { x1: s.p50, x2: s.p50, y1: s.y - 9, y2: s.y + 9, class: 'mc-median', 'stroke-width': 2, stroke: 'currentColor' }));
      }
      for (const d of s.dots) row.append(el('circle', { cx: d.x.toFixed(1), cy: d.y.toFixed(1), r: 2, class: 'mc-dot', fill: 'currentColor', 'fill-opacity': 0.6 }));
      svg.append(row);
    }
    return h('figure.montecarlo-plot', {}, svg, h('figcaption', {}, 'Each dot is one flight on one drawn truth vehicle; the bar spans p5–p95, the tick is the median.'));
  }

  private bakeoffTable(t: BakeOff, elapsedMs: number): void {
    const rows = bakeoffRows(t);
    const sources = [...new Map(rows.map((r) => [`${r.controller} ${r.gains}`, r.gainsSource])).entries()];
    fill(
      this.bakeOut,
      h(
        'table.compare-table.bakeoff-table',
        { id: 'bakeoff-table' },
        h('caption', {}, `Bake-off (${t.kind}): ${t.maneuver} on the ${t.plant} plant, seeds ${t.seeds[0]}–${t.seeds.at(-1)}; mean ± std [min, max]; ${fmtMs(elapsedMs)}`),
        h(
          'thead',
          {},
          h(
            'tr',
            {},
            [
              'controller',
              'gains',
              `ρ (2.75) over ${optionLabel(this.app.settings, 'metrics', 'rho_window', t.rho_window)}, rad`,
              'Δρ vs first',
              `RMS ρ (4.49) over ${optionLabel(this.app.settings, 'metrics', 'rho_window', t.rho_window)}`,
              'Θ max, deg',
              'altitude lost, m',
              'crashes',
            ].map((c) => h('th', { scope: 'col' }, c)),
          ),
        ),
        h(
          'tbody',
          {},
          rows.map((r) =>
            h(
              'tr',
              { 'data-controller': r.controller, 'data-best': r.best ? 'true' : null },
              h('th', { scope: 'row' }, r.controller),
              h('td.gains', { title: r.gainsSource }, r.gains),
              h('td.num', {}, r.rho),
              h('td.num', {}, r.change),
              h('td.num', {}, r.rms),
              h('td.num', {}, r.theta),
              h('td.num', {}, r.lost),
              h('td.num', {}, r.crashes),
            ),
          ),
        ),
      ),
      h('ul.gain-sources', { id: 'bakeoff-gains' }, sources.map(([k, src]) => h('li', {}, h('strong', {}, k), `: ${src}`))),
    );
  }

  render(): void {
    this.stale = false;
    const app = this.app;
    const pal = palette(app.dark);
    const head = h(
      'tr',
      {},
      h('th', { scope: 'col' }, 'metric (simulation)'),
      h('th', { scope: 'col' }, 'current'),
      app.pins.map((p, i) =>
        h(
          'th',
          { scope: 'col' },
          h('span.swatch', { style: `background:${pal.pins[i % pal.pins.length]}`, 'aria-hidden': 'true' }),
          ` ${p.label} `,
          h('button.small', { type: 'button', 'aria-label': `Unpin ${p.label}`, onclick: () => app.unpin(p.key) }, '×'),
        ),
      ),
    );
    const cur = app.run?.metrics;
    const rows = METRIC_ROWS.map((r) =>
      h(
        'tr',
        { 'data-metric': r.key },
        h('th', { scope: 'row' }, `${cur ? metricLabel(r, cur, app.settings) : r.label}${r.unit ? ` (${r.unit})` : ''}`),
        h('td.num', {}, cur ? showMetric(r.get(cur)) : '–'),
        app.pins.map((p) => {
          const m = p.run.metrics;
          // a pinned run over another ρ window says so next to its figure
          const w = m.rho_window;
          const other = r.windowed && w && w !== cur?.rho_window;
          return h('td.num', {}, showMetric(r.get(m)), other ? ` (over ${optionLabel(app.settings, 'metrics', 'rho_window', w)})` : '');
        }),
      ),
    );
    const diffs = app.pins.map((p) => {
      const d = diffConfigs(app.store.config, p.config);
      return h(
        'details',
        {},
        h('summary', {}, `${p.label}: ${d.length} setting${d.length === 1 ? '' : 's'} differ from the current run`),
        h('ul', {}, d.slice(0, 40).map((e) => h('li', {}, h('code', {}, e.path), `: ${showValue(e.after)} (current ${showValue(e.before)})`))),
      );
    });
    this.el.replaceChildren(
      h('h2', {}, 'Compare'),
      h(
        'div.row',
        {},
        h('button', { type: 'button', id: 'pin-run', disabled: !app.run, onclick: () => this.pinCurrent() }, 'Pin current run'),
        h('button', { type: 'button', id: 'share-compare', disabled: app.pins.length === 0, onclick: () => void this.share() }, 'Share comparison link'),
        h('button', { type: 'button', disabled: app.pins.length === 0, onclick: () => this.clear() }, 'Unpin all'),
      ),
      this.msg,
      app.pins.length ? h('table.compare-table', { id: 'compare-table' }, h('thead', {}, head), h('tbody', {}, rows)) : h('p.hint', {}, 'Pin runs (different gains, controllers or plants) to overlay them on every plot.'),
      ...diffs,
      this.bake,
    );
    fill(this.bake, this.renderBakeoffForm(), this.bakeOut);
    this.formReady = app.controllers.length > 0 && app.settings !== null;
  }

  private pinCurrent(): void {
    const app = this.app;
    if (!app.run || !app.runConfig) return;
    const n = app.pins.length + 1;
    const label = `run ${n}`;
    app.pin(app.run, clone(app.runConfig), label);
  }

  private clear(): void {
    for (const p of [...this.app.pins]) this.app.unpin(p.key);
  }

  private async share(): Promise<void> {
    this.msg.textContent = 'Saving pinned runs…';
    try {
      for (const p of this.app.pins) {
        if (!p.presetId) {
          const saved = await api.savePreset(`compare: ${p.label}`, `pinned run (${p.config.maneuver.name})`, p.config);
          p.presetId = saved.id;
          if (saved.owner_token) localStorage.setItem(`aerobat-token-${saved.id}`, saved.owner_token);
        }
      }
      const link = permalink(location.origin, { kind: 'compare', ids: this.app.pins.map((p) => p.presetId!) });
      this.msg.replaceChildren('Comparison link: ', h('a', { href: link, id: 'compare-link' }, link));
    } catch (e) {
      this.msg.textContent = `Could not share: ${toApiError(e).message}`;
    }
  }

  /** Opens a shared comparison: simulates every preset and pins it. */
  async open(ids: string[]): Promise<void> {
    this.msg.textContent = `Loading ${ids.length} pinned runs…`;
    for (const id of ids) {
      try {
        const p = await api.getPreset(id);
        const run = fromFullRun(await api.simulate(p.config, 2000));
        this.app.pin(run, p.config, p.title.replace(/^compare: /, '') || id, id);
      } catch (e) {
        this.msg.textContent = `Could not load ${id}: ${toApiError(e).message}`;
        return;
      }
    }
    this.msg.textContent = '';
  }
}

function fmtMs(ms: number): string {
  return ms >= 1000 ? `${(ms / 1000).toFixed(1)} s` : `${ms.toFixed(0)} ms`;
}
