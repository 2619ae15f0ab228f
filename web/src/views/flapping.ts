// The flapping-wing view (`/flapping…`, Chapter 6): RoboBee and Bee+ from
// GET /api/flapping — the vehicle picker, the robot's quantities with their
// units and sources, the presets, the controller's gains and options, the
// plant / tether / motion-capture / loop-rate sections and the flight plan's
// segments, all as forms built from the catalogue; every edit re-simulates
// (POST /api/flapping/simulate, debounced, latest wins) and the plots, the
// metrics (simulation), the feasibility report (closed-form estimate) and
// the 3D view follow. No range, default or unit is written here.

import type { ControllerInfo, Json, Setting, VehicleInfo } from '../api/types';
import { flappingApi, type FlapperConfig, type FlapperPhase, type FlapperRun, type FlapperVehicleInfo, type FlappingCatalogue } from '../api/flapping';
import { api, toApiError } from '../api/http';
import { Chart, ChartGroup, type ChartSpec } from '../plots/chart';
import { palette, type Palette } from '../plots/defs';
import { routePath, type Route } from '../state/codec';
import {
  FLAP_METRIC_ROWS,
  LatestClient,
  addSegment,
  clippedCount,
  controllerInfo,
  controllerKind,
  flapperBands,
  flapperId,
  flapperPlots,
  fmtMetric,
  fmtValue,
  gainValue,
  moveSegment,
  optionValue,
  parseChoice,
  readSection,
  readSegment,
  removeSegment,
  segmentPath,
  setControllerKind,
  setGain,
  setOption,
  sourceKind,
  startConfig,
  vehicleChoices,
  writeSection,
  writeSegment,
  type FlapPlot,
} from '../state/flapping';
import { settingForm, withComponent } from '../state/settings';
import { clearFieldErrors, configPath, flagField, numberField, selectField, showFieldError } from '../ui/fields';
import { fill, h, nextId, setText } from '../ui/dom';
import { delayedBusy } from '../ui/busy';
import type { FlapperScene, FlapperColors } from '../three/flapper3d';

/** Samples asked for while a control is dragged, and otherwise. */
const DRAG_POINTS = 600;
const FULL_POINTS = 2000;
const SOFTWARE_GL = /swiftshader|llvmpipe|softpipe|lavapipe|software|basic render|apple software/i;

function sceneColors(dark: boolean): FlapperColors {
  return dark
    ? { background: '#15171a', grid: '#3a3f46', path: '#E69F00', reference: '#9aa0a6', body: '#d9d9d9', wing: '#56B4E9', forward: '#D55E00' }
    : { background: '#f4f5f7', grid: '#c4c8ce', path: '#E69F00', reference: '#6b6f75', body: '#333333', wing: '#0072B2', forward: '#D55E00' };
}

function bandColors(): Record<FlapperPhase, string> {
  return {
    takeoff: 'rgba(86,180,233,0.12)',
    hover: 'transparent',
    altitude_step: 'rgba(0,158,115,0.10)',
    position_step: 'rgba(230,159,0,0.13)',
    land: 'rgba(120,120,120,0.12)',
    climb: 'rgba(86,180,233,0.16)',
    flip: 'rgba(213,94,0,0.15)',
    recover: 'rgba(204,121,167,0.15)',
    landed: 'transparent',
  };
}

function seriesColor(p: Palette, k: number): string {
  return k < 0 ? p.ref : ([p.b1, p.b2, p.b3, p.r4, p.ghost][k] ?? p.r1);
}

/** The choices of the vehicle picker as select options (flapping robots marked as such). */
export function pickerOptions(quads: readonly VehicleInfo[], flappers: readonly FlapperVehicleInfo[]): { value: string; label: string }[] {
  return vehicleChoices(quads, flappers).map((c) => ({ value: c.value, label: c.family === 'flapping' ? `${c.label} (flapping-wing robot)` : `${c.label} (quadrotor)` }));
}

/** Where a picker choice leads: the quadrotor editor with that vehicle, or the flapping-wing view of that robot. */
export function pickerTarget(value: string): string | null {
  const c = parseChoice(value);
  if (!c) return null;
  return c.family === 'flapping' ? routePath({ kind: 'flapping', robot: c.id }) : `/?vehicle=${encodeURIComponent(c.id)}`;
}

export class FlappingView {
  readonly group = new ChartGroup('flapping');
  cat: FlappingCatalogue;
  config: FlapperConfig;
  presetId: string | null;
  run: FlapperRun | null = null;
  /** Runs received (test figure). */
  runs = 0;
  lastMs = NaN;
  readonly client: LatestClient<{ config: FlapperConfig; points: number }, FlapperRun>;
  scene: FlapperScene | null = null;
  private dark: boolean;
  private editor = h('aside.editor', { 'aria-label': 'Flapping-wing editor', id: 'flap-editor' });
  private errBanner = h('div.error-banner', { id: 'flap-error', role: 'alert', hidden: true });
  private metricsBody = h('tbody');
  private feasBox = h('div', { id: 'flap-feasibility' });
  private exitLine = h('p.hint', { id: 'flap-exit' });
  private plotsEl = h('div.plots', { id: 'flap-plots' });
  private charts = new Map<string, Chart>();
  private box3d = h('div.three-box.flap-3d', { id: 'flap-3d' });
  private scrub: HTMLInputElement;
  private timeOut: HTMLOutputElement;
  private t = 0;
  private playing = false;
  private last = 0;
  private busyEl = h('span.busy', { id: 'busy', 'aria-hidden': 'true' });
  private rate = h('span.rate', { id: 'rate' });
  private picker: HTMLElement;
  /** Frame the 3D camera on the next run's trajectory (a preset was loaded). */
  private reframe = false;

  constructor(cat: FlappingCatalogue, quads: VehicleInfo[], config: FlapperConfig, presetId: string | null, dark: boolean) {
    this.cat = cat;
    this.config = config;
    this.presetId = presetId;
    this.dark = dark;
    this.client = new LatestClient(
      (r) => flappingApi.simulate(r.config, r.points),
      {
        result: (run, info) => this.onRun(run, info.ms),
        error: (e) => this.showError(toApiError(e).body),
        busy: delayedBusy(this.busyEl, (on) => (this.busyEl.textContent = on ? 'simulating…' : '')),
      },
      120,
    );
    const pid = nextId('picker');
    const sel = h(
      'select',
      { id: pid, 'data-field': 'vehicle' },
      pickerOptions(quads, cat.vehicles).map((o) => h('option', { value: o.value, selected: o.value === `flapping:${flapperId(config)}` }, o.label)),
    );
    sel.addEventListener('change', () => {
      const to = pickerTarget(sel.value);
      if (to) location.assign(to);
    });
    this.picker = h('span.picker', {}, h('label', { for: pid }, 'Vehicle '), sel);
    const sid = nextId('scrub');
    this.scrub = h('input', { id: sid, type: 'range', min: 0, max: 1000, step: 1, value: 0, 'aria-label': '3D time' });
    this.timeOut = h('output', { for: sid, id: 'flap-scrub-time' }, 't = 0.000 s');
    this.scrub.addEventListener('input', () => {
      this.t = (Number(this.scrub.value) / 1000) * this.duration();
      this.applyTime(true);
    });
    this.group.onScrub = (t) => {
      this.t = t;
      this.applyTime(false);
    };
  }

  get vehicle(): FlapperVehicleInfo {
    const id = flapperId(this.config);
    return this.cat.vehicles.find((v) => v.id === id) ?? this.cat.vehicles[0]!;
  }

  mount(root: HTMLElement): void {
    const play = h('button', { type: 'button', id: 'flap-play', 'aria-pressed': 'false' }, 'Play');
    play.addEventListener('click', () => {
      this.playing = !this.playing;
      play.textContent = this.playing ? 'Pause' : 'Play';
      play.setAttribute('aria-pressed', String(this.playing));
      if (this.playing) {
        if (this.t >= this.duration()) this.t = 0;
        this.last = performance.now();
        requestAnimationFrame(this.tick);
      }
    });
    const metrics = h(
      'table.metrics-table',
      { id: 'flap-metrics' },
      h('caption', {}, h('span.sim-label', {}, 'simulation'), ' — figures of the simulated flight (POST /api/flapping/simulate)'),
      h('thead', {}, h('tr', {}, h('th', {}, 'metric'), h('th', {}, 'value'), h('th', {}, 'unit'))),
      this.metricsBody,
    );
    const cert = h(
      'div.cert-badge',
      { id: 'flap-cert', role: 'status', 'data-state': 'none' },
      h('strong', {}, 'No certificate for this robot'),
      h('p.cert-sentence', {}, this.cat.certificate),
    );
    fill(
      root,
      h(
        'header.top',
        {},
        h('h1', {}, 'Aerobat'),
        h('span.tagline', {}, 'insect-scale flapping-wing robots (Chapter 6) — every number here is a simulation unless labelled an estimate or a source'),
        this.picker,
        h('div.spacer'),
        this.busyEl,
        this.rate,
      ),
      h(
        'main.layout',
        {},
        this.editor,
        h(
          'div.output',
          {},
          this.errBanner,
          cert,
          h(
            'div.overview',
            {},
            h('section', { 'aria-label': 'Metrics' }, metrics, this.exitLine, this.feasBox),
            h(
              'section.view3d',
              { 'aria-label': '3D view' },
              this.box3d,
              h('p.hint', { id: 'flap-3d-scale' }, ''),
              h('div.controls3d.row', {}, play, this.scrub, this.timeOut),
            ),
          ),
          this.plotsEl,
        ),
      ),
    );
    this.renderEditor();
    this.resimulate(true);
  }

  // ---- the editor ----

  renderEditor(): void {
    const v = this.vehicle;
    fill(this.editor, this.presetsSection(), this.robotSection(v), this.controllerSection(v), this.planSection(), ...this.cat.sections.map((s) => this.settingsSection(s.key, s.label, s.settings)));
  }

  /** Applies an edit and re-simulates (at drag resolution until `final`). */
  edit(fn: (c: FlapperConfig) => void, final: boolean, rerender = false): void {
    const c = structuredClone(this.config);
    fn(c);
    this.config = c;
    if (rerender) this.renderEditor();
    this.resimulate(final);
  }

  resimulate(final: boolean): void {
    this.client.request({ config: structuredClone(this.config), points: final ? FULL_POINTS : DRAG_POINTS }, false);
  }

  private presetsSection(): HTMLElement {
    const list = h(
      'ul.preset-list',
      { id: 'flap-presets' },
      this.cat.presets.map((p) => {
        const b = h('button', { type: 'button', 'data-preset': p.id, 'aria-pressed': String(p.id === this.presetId), title: p.description }, p.title);
        b.addEventListener('click', () => this.loadPreset(p.id));
        return h('li', {}, b);
      }),
    );
    const cur = this.cat.presets.find((p) => p.id === this.presetId);
    return h('details.flap-section', { open: true }, h('summary', {}, 'Presets'), list, cur ? h('p.desc', { id: 'flap-preset-desc' }, cur.description) : null);
  }

  loadPreset(id: string): void {
    const p = this.cat.presets.find((x) => x.id === id);
    if (!p) return;
    this.presetId = id;
    this.config = structuredClone(p.config);
    this.reframe = true;
    history.replaceState(null, '', routePath({ kind: 'flapping', preset: id }));
    const sel = this.picker.querySelector('select');
    if (sel) sel.value = `flapping:${flapperId(this.config)}`;
    this.renderEditor();
    this.resimulate(true);
  }

  private robotSection(v: FlapperVehicleInfo): HTMLElement {
    const rows = v.quantities.map((q) => {
      const kind = sourceKind(q);
      return h(
        'tr',
        { 'data-quantity': q.name, 'data-source': kind },
        h('th', { scope: 'row', title: [q.doc, q.equation].filter(Boolean).join('; ') || null }, q.label),
        h('td.num', {}, fmtValue(q.default)),
        h('td', {}, q.unit || '—'),
        h('td.source', {}, kind === 'seed' ? null : h('span.tag', { 'data-kind': kind }, kind), ' ', q.source),
      );
    });
    const derived = h(
      'p.hint',
      { id: 'flap-derived' },
      `${v.wings} wings; drive channels: ${v.channels.join(', ')}. From the vehicle file: k_f = ${fmtMetric(v.k_f_n_per_v)} N/V, k_s = ${fmtMetric(v.k_s_n_per_v)} N/V (6.4), weight ${fmtMetric(v.weight_n)} N, largest lift / weight ${fmtMetric(v.lift_to_weight)}.`,
    );
    return h(
      'details.flap-section',
      { open: true },
      h('summary', {}, `Robot: ${v.name}`),
      derived,
      h('table.metrics-table.quantities', { id: 'flap-quantities' }, h('caption', {}, 'vehicle file: value, unit and source (tagged where the value is an estimate or an assumption)'), h('thead', {}, h('tr', {}, h('th', {}, 'quantity'), h('th', {}, 'value'), h('th', {}, 'unit'), h('th', {}, 'source'))), h('tbody', {}, rows)),
    );
  }

  private controllerSection(v: FlapperVehicleInfo): HTMLElement {
    const kind = controllerKind(this.config, v);
    const info = controllerInfo(v, kind);
    const kinds = selectField(
      'controller.kind',
      'controller',
      v.controllers.map((c) => ({ value: c.kind, label: `${c.label} ${c.equation}` })),
      kind,
      (k) => {
        const next = controllerInfo(v, k);
        if (next) this.edit((c) => setControllerKind(c, next), true, true);
      },
    );
    return h('details.flap-section', { open: true, id: 'flap-controller' }, h('summary', {}, 'Controller'), kinds, info ? this.gainFields(info) : null);
  }

  private gainFields(info: ControllerInfo): HTMLElement {
    const fields: HTMLElement[] = [];
    for (const g of info.gains) {
      const vals = gainValue(this.config, info, g);
      for (let i = 0; i < g.len; i++) {
        const path = g.len === 1 ? `controller.${g.name}` : `controller.${g.name}[${i}]`;
        fields.push(
          numberField({
            path,
            label: g.len === 3 ? `${g.label} ${['b1', 'b2', 'b3'][i]} ${g.equation}` : `${g.label} ${g.equation}`,
            unit: g.unit,
            min: g.min,
            max: g.max,
            log: g.log_scale,
            minExclusive: g.min_exclusive,
            integer: g.integer,
            value: vals[i] ?? g.default[i] ?? 0,
            title: [g.doc, `default ${g.default.join(', ')}`].filter(Boolean).join('; '),
            onValue: (x, final) => this.edit((c) => setGain(c, info, g, i, x), final),
          }),
        );
      }
    }
    for (const o of info.options) {
      const opts = o.type === 'choice' ? (o.options ?? []).map((x) => ({ value: x.value, label: x.label, title: x.doc })) : [];
      fields.push(selectField(`controller.${o.name}`, `${o.label} ${o.equation}`, opts, optionValue(this.config, info, o), (x) => this.edit((c) => setOption(c, info, o, x), true), o.doc));
    }
    return h('div.gains', {}, fields);
  }

  /** The fields of one setting at `path`; `write` stores the whole new value. */
  private settingFields(s: Setting, path: string, value: Json | undefined, write: (c: FlapperConfig, v: Json) => void): HTMLElement[] {
    const form = settingForm(s, path, value);
    return form.fields.map((f, i) => {
      if (f.type === 'flag') return flagField(f.path, f.label, f.value, (x) => this.edit((c) => write(c, x), true), f.title);
      if (f.type === 'choice') return selectField(f.path, f.label, f.options, f.value, (x) => this.edit((c) => write(c, x), true), f.title);
      // A range as wide as the number line (a rotation axis) gets no slider.
      const slider = f.min !== undefined && f.max !== undefined && Number.isFinite(f.max - f.min);
      return numberField({ ...f, slider, onValue: (x, final) => this.edit((c) => write(c, withComponent(s, value, i, x)), final) });
    });
  }

  private settingsSection(key: string, label: string, settings: Setting[]): HTMLElement {
    const fields = settings.flatMap((s) =>
      this.settingFields(s, `${key}.${s.name}`, readSection(this.config, key, s.name), (c, v) => {
        writeSection(c, key, s.name, v);
      }),
    );
    return h('details.flap-section', { 'data-section': key }, h('summary', {}, label), fields);
  }

  private planSection(): HTMLElement {
    const segs = this.config.plan.segments;
    const items = segs.map((seg, i) => {
      const kind = typeof seg.kind === 'string' ? seg.kind : '';
      const info = this.cat.segments.find((s) => s.kind === kind);
      const fields = (info?.settings ?? []).flatMap((s) => this.settingFields(s, segmentPath(i, s.name), readSegment(this.config, i, s.name), (c, v) => writeSegment(c, i, s.name, v)));
      const rot = kind === 'flip' ? this.cat.rotation.flatMap((s) => this.settingFields(s, segmentPath(i, s.name, true), readSegment(this.config, i, s.name, true), (c, v) => writeSegment(c, i, s.name, v, true))) : [];
      const up = h('button', { type: 'button', 'aria-label': `move segment ${i + 1} up`, disabled: i === 0 }, '↑');
      const down = h('button', { type: 'button', 'aria-label': `move segment ${i + 1} down`, disabled: i === segs.length - 1 }, '↓');
      const del = h('button', { type: 'button', 'aria-label': `remove segment ${i + 1}` }, 'Remove');
      up.addEventListener('click', () => this.edit((c) => moveSegment(c, i, -1), true, true));
      down.addEventListener('click', () => this.edit((c) => moveSegment(c, i, 1), true, true));
      del.addEventListener('click', () => this.edit((c) => removeSegment(c, i), true, true));
      return h('fieldset.segment', { 'data-segment': i }, h('legend', {}, `${i + 1}. ${info?.label ?? kind}`), fields, rot.length ? h('div.rotation', {}, h('p.hint', {}, 'rotation (2.6)–(2.9)'), rot) : null, h('div.row', {}, up, down, del));
    });
    const addId = nextId('addseg');
    const addSel = h('select', { id: addId }, this.cat.segments.map((s) => h('option', { value: s.kind }, s.label)));
    const add = h('button', { type: 'button', id: 'flap-add-segment' }, 'Add segment');
    add.addEventListener('click', () => this.edit((c) => addSegment(c, this.cat, addSel.value), true, true));
    const pathErr = h('output.err', { role: 'alert', hidden: true });
    return h('details.flap-section', { open: true, id: 'flap-plan' }, h('summary', {}, 'Flight plan'), items, h('div.row', {}, h('label', { for: addId }, 'new segment'), addSel, add), pathErr);
  }

  // ---- results ----

  private showError(err: { field?: string | null; message: string } | null): void {
    clearFieldErrors();
    if (!err) {
      this.errBanner.hidden = true;
      return;
    }
    const placed = err.field ? showFieldError(err.field, err.message) : false;
    this.errBanner.hidden = false;
    fill(
      this.errBanner,
      h('strong', {}, 'The server refused this configuration'),
      err.field ? h('span', {}, ' — field ', h('code', {}, configPath(err.field))) : null,
      `: ${err.message}`,
      placed ? h('span.hint', {}, ' (shown next to the field)') : null,
    );
  }

  private onRun(run: FlapperRun, ms: number): void {
    this.run = run;
    this.runs += 1;
    this.lastMs = ms;
    this.showError(null);
    setText(this.rate, `${ms.toFixed(0)} ms round trip · ${run.telemetry.t_s.length} of ${run.telemetry_samples} samples drawn`);
    this.fillMetrics(run);
    this.fillFeasibility(run);
    this.drawPlots(run);
    void this.draw3d(run);
  }

  private fillMetrics(run: FlapperRun): void {
    this.metricsBody.replaceChildren(
      ...FLAP_METRIC_ROWS.map((r) => h('tr', { 'data-metric': r.key }, h('th', { scope: 'row' }, r.label), h('td.num', {}, fmtMetric(r.get(run.metrics))), h('td', {}, r.unit))),
      ...run.metrics.flips.map((f, k) =>
        h(
          'tr',
          { 'data-metric': `flip_${k}` },
          h('th', { scope: 'row' }, `flip ${k + 1} (segment ${f.segment + 1}): achieved / target angle`),
          h('td.num', {}, `${fmtMetric((f.achieved_angle_rad * 180) / Math.PI)} / ${fmtMetric((f.target_angle_rad * 180) / Math.PI)}`),
          h('td', {}, `deg; lowest ${fmtMetric(f.lowest_altitude_m * 1e3)} mm; ${f.recovered ? 'recovered' : 'not recovered'}`),
        ),
      ),
    );
    setText(this.exitLine, `Run ended: ${run.exit.status} at t = ${run.exit.t_s.toFixed(3)} s — ${run.exit.reason} (simulation, physics at ${run.physics_rate_hz} Hz, controller ${run.controller}).`);
  }

  private fillFeasibility(run: FlapperRun): void {
    const f = run.feasibility;
    fill(
      this.feasBox,
      h(
        'table.metrics-table',
        { 'data-feasible': String(f.feasible) },
        h('caption', {}, h('span.sim-label', {}, 'estimate (closed-form)'), ` — feasibility: ${f.feasible ? 'feasible' : `not feasible, first failure: ${f.first_failure ?? '?'}`}`),
        h('thead', {}, h('tr', {}, h('th', {}, 'check'), h('th', {}, 'value / limit'), h('th', {}, 'ok'), h('th', {}, 'why'))),
        h(
          'tbody',
          {},
          f.checks.map((c) =>
            h(
              'tr',
              { 'data-check': c.check, 'data-ok': String(c.ok) },
              h('th', { scope: 'row' }, c.segment === null || c.segment === undefined ? c.check : `${c.check} (segment ${c.segment + 1})`),
              h('td.num', {}, `${fmtMetric(c.value)} / ${fmtMetric(c.limit)} ${c.unit}`),
              h('td', {}, c.ok ? 'yes' : 'no'),
              h('td', {}, c.message),
            ),
          ),
        ),
      ),
    );
  }

  private drawPlots(run: FlapperRun): void {
    const pal = palette(this.dark);
    const plots = flapperPlots(run);
    const bands = flapperBands(run);
    const colors = bandColors();
    const ids = new Set(plots.map((p) => p.id));
    for (const [id, c] of this.charts) {
      if (ids.has(id)) continue;
      c.destroy();
      this.charts.delete(id);
    }
    for (const p of plots) {
      let chart = this.charts.get(p.id);
      const spec = this.spec(p, pal);
      if (!chart) {
        const holder = h('div.plot', { 'data-plot': p.id });
        this.plotsEl.append(holder);
        chart = new Chart(holder, spec, this.group);
        this.charts.set(p.id, chart);
      } else chart.setSpec(spec);
      chart.setDecor({
        bands,
        bandColors: colors,
        ...(p.flags ? { flags: p.flags.filter((f) => f.spans.length > 0).map((f) => ({ label: f.label, color: seriesColor(pal, f.color), spans: f.spans })) } : {}),
      });
      chart.setData(p.data);
      chart.sync();
      const holder = chart.el.parentElement;
      if (p.id === 'drive' && holder) {
        let note = holder.querySelector<HTMLElement>('.clip-note');
        if (!note) holder.append((note = h('p.hint.clip-note', {})));
        const counts = run.channels.map((n, k) => `${n}: ${clippedCount(run, k)}`).join(', ');
        setText(note, `Bars along the bottom (colour of the channel): samples where that channel's drive is clipped at its limit. Clipped samples drawn — ${counts}.`);
      }
    }
  }

  private spec(p: FlapPlot, pal: Palette): ChartSpec {
    return {
      title: p.title,
      unit: p.unit,
      text: pal.text,
      grid: pal.grid,
      series: p.series.map((s) => ({ label: s.label, stroke: seriesColor(pal, s.color), ...(s.dash ? { dash: [5, 3] } : {}) })),
    };
  }

  // ---- 3D ----

  private duration(): number {
    const t = this.run?.telemetry.t_s;
    return t && t.length ? t[t.length - 1]! : 1;
  }

  private async draw3d(run: FlapperRun): Promise<void> {
    if (!this.scene) {
      const mod = await import('../three/flapper3d');
      if (this.scene) return;
      const probe = document.createElement('canvas').getContext('webgl2');
      const info = probe?.getExtension('WEBGL_debug_renderer_info');
      const name = info && probe ? String(probe.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '';
      this.scene = new mod.FlapperScene(this.box3d, sceneColors(this.dark), !SOFTWARE_GL.test(name));
      const scale = document.getElementById('flap-3d-scale');
      if (scale) scale.textContent = `The robot is drawn ${mod.MODEL_SCALE}× its size (wingspan ${fmtMetric(run.vehicle.wingspan_m * 1e3)} mm); the trajectory (orange) and the reference (grey) at true scale, grid cells 1 cm. Simulation.`;
    }
    const tm = run.telemetry;
    this.scene.setTrack({
      t_s: tm.t_s,
      pos: tm.pos_world_m,
      ref: tm.pos_ref_m,
      quat: tm.q_world_from_body,
      wings: run.vehicle.wings,
      wingspan_m: run.vehicle.wingspan_m,
      wing_height_m: run.vehicle.wing_height_m,
    });
    if (this.reframe) {
      this.reframe = false;
      this.scene.frame();
    }
    this.applyTime(false);
  }

  private applyTime(fromScrubber: boolean): void {
    const d = this.duration();
    this.t = Math.min(Math.max(0, this.t), d);
    this.scene?.setTime(this.t);
    setText(this.timeOut, `t = ${this.t.toFixed(3)} s`);
    if (!fromScrubber) this.scrub.value = String(Math.round((this.t / d) * 1000));
    else this.group.setScrub(this.t);
  }

  private tick = (now: number): void => {
    if (!this.playing) return;
    this.t += (now - this.last) / 1000;
    this.last = now;
    if (this.t >= this.duration()) {
      this.t = this.duration();
      this.playing = false;
      const b = document.getElementById('flap-play');
      if (b) {
        b.textContent = 'Play';
        b.setAttribute('aria-pressed', 'false');
      }
    }
    this.applyTime(false);
    this.group.setScrub(this.t);
    if (this.playing) requestAnimationFrame(this.tick);
  };
}

declare global {
  interface Window {
    /** The flapping-wing view for the e2e tests (read-only use). */
    aerobatFlapping?: FlappingView;
  }
}

/** Boots the flapping-wing view for `route` (`/flapping`, `/flapping/<preset>`, `/flapping/robot/<id>`). */
export async function bootFlapping(root: HTMLElement, route: Extract<Route, { kind: 'flapping' }>, dark: boolean): Promise<void> {
  root.replaceChildren(h('p.loading', { role: 'status' }, 'Loading the flapping-wing catalogue…'));
  let cat: FlappingCatalogue;
  let quads: VehicleInfo[] = [];
  try {
    [cat, quads] = await Promise.all([flappingApi.catalogue(), api.vehicles().catch(() => [] as VehicleInfo[])]);
  } catch (e) {
    root.replaceChildren(h('div.fatal', { role: 'alert' }, h('h1', {}, 'Aerobat'), h('p', {}, `The server did not answer: ${toApiError(e).message}`)));
    return;
  }
  const preset = 'preset' in route ? cat.presets.find((p) => p.id === route.preset) : undefined;
  const robot = 'robot' in route && cat.vehicles.some((v) => v.id === route.robot) ? route.robot : null;
  const start = preset
    ? { presetId: preset.id, config: structuredClone(preset.config) }
    : robot
      ? startConfig(cat, robot)
      : cat.presets[0]
        ? { presetId: cat.presets[0].id, config: structuredClone(cat.presets[0].config) }
        : startConfig(cat, cat.vehicles[0]?.id ?? '');
  const view = new FlappingView(cat, quads, start.config, start.presetId, dark);
  window.aerobatFlapping = view;
  view.mount(root);
  const missing = 'preset' in route && !preset ? `No flapping-wing preset "${route.preset}"; showing ${start.presetId ?? 'the default plan'}.` : '';
  if (missing) root.querySelector('main')?.before(h('div.error-banner', { role: 'alert' }, missing));
}
