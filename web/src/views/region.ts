// Region page: a certified-region map of the current configuration over two
// of its parameters (POST /api/region/fields names them, with their ranges,
// units and values), streamed coarse to fine over /api/region/ws and drawn as
// a heat map: certified cells coloured by the guaranteed decay rate
// ρ3/(2ρ2), uncertified cells grey, the certified boundary as the server's
// contour, the current values as a marker. Every number is a bound. A click
// on a cell loads its two values into the editor (one undo step).

import type { App } from '../app';
import { toApiError } from '../api/http';
import type { ApiErrorBody, JsonObject, RunConfig } from '../api/types';
import { RegionStream, regionFields, type RegionAxisOut, type RegionField, type RegionFields, type RegionMessage, type RegionRequest, type RegionScale, type RegionSegment } from '../api/region';
import { clone, getPath, jsonEqual } from '../state/patch';
import { matchField } from '../ui/fields';
import { h, nextId, setText } from '../ui/dom';
import { ramp } from '../state/sweep';
import {
  RegionGrid,
  axisMap,
  axisSpan,
  cellColor,
  cellCoord,
  contourCoord,
  decayScale,
  scaleValue,
  type ColourScale,
  initialRange,
  describeCell,
  fmt,
  loadCell,
  writeField,
  tickLabel,
  ticks,
  type AxisMap,
} from '../state/region';
import { fullGains } from './gains';

/** The plot area inside the canvas (pixels of the canvas). */
const PAD = { left: 78, right: 16, top: 14, bottom: 52 };

interface AxisForm {
  field: HTMLSelectElement;
  lo: HTMLInputElement;
  hi: HTMLInputElement;
  scale: HTMLSelectElement;
  range: HTMLElement;
  el: HTMLElement;
}

/** The map being shown: its axes, grid and contour. */
interface Shown {
  x: RegionAxisOut;
  y: RegionAxisOut;
  ax: AxisMap;
  ay: AxisMap;
  grid: RegionGrid;
  contour: RegionSegment[];
  current: { x: number; y: number };
  controller: string;
  /** The γ of every node (null: each node's best, or a hull check). */
  gamma: { mode: string; gamma_per_s?: number | null };
  method: string;
  done: boolean;
}

/** What γ the shown map's certificates use. */
function gammaText(s: Shown): string {
  if (s.method !== 'proposition_2_5') return `${s.method}: no γ`;
  const g = s.gamma.gamma_per_s;
  return g === null || g === undefined ? 'γ: each cell at its own best of the Table 3.1 values' : `γ = ${g} 1/s at every cell (${s.gamma.mode})`;
}

export class RegionPanel {
  /** The editor tab: fields, ranges, resolution, compute. */
  readonly el: HTMLElement;
  /** The map (output column), hidden until a map has been asked for. */
  readonly plotsEl: HTMLElement;
  private app: App;
  /** The fields of the configuration a map can vary (POST /api/region/fields). */
  fields: RegionField[] = [];
  private axes: { x: AxisForm; y: AxisForm };
  private nInput: HTMLInputElement;
  private nRange: HTMLElement;
  private gammaSelect: HTMLSelectElement;
  private gammaValue: HTMLInputElement;
  private gammaDoc: HTMLElement;
  private computeBtn: HTMLButtonElement;
  private progressOut: HTMLOutputElement;
  private msg: HTMLElement;
  private errs = new Map<string, HTMLOutputElement>();
  private canvas: HTMLCanvasElement;
  private colorbar: HTMLCanvasElement;
  private legend: HTMLElement;
  private readout: HTMLElement;
  private loaded: HTMLElement;
  private staleEl: HTMLElement;
  /** The configuration the shown map was asked for. */
  private requested: RunConfig | null = null;
  private stream: RegionStream | null = null;
  private frame = 0;
  /** The cell the read-out shows (mouse or arrow keys). */
  private cursor: { ix: number; iy: number } | null = null;
  /** The map shown (the e2e test reads it). */
  map: Shown | null = null;

  constructor(app: App) {
    this.app = app;
    this.axes = { x: this.axisForm('x'), y: this.axisForm('y') };
    const nid = nextId('region-n');
    this.nInput = h('input', { id: nid, type: 'number', step: '1', 'data-region': 'n', placeholder: 'server default', 'aria-describedby': `${nid}-err` });
    this.nRange = h('span.range');
    const gid = nextId('region-gamma');
    const gvid = nextId('region-gamma-value');
    this.gammaSelect = h('select', { id: gid, 'data-region': 'gamma' });
    this.gammaValue = h('input', { id: gvid, type: 'number', step: 'any', 'data-region': 'gamma_per_s', 'aria-describedby': `${gvid}-err`, hidden: true });
    this.gammaDoc = h('span.hint');
    this.gammaSelect.addEventListener('change', () => this.showGammaDoc());
    this.computeBtn = h('button.primary', { type: 'button', id: 'region-compute' }, 'Compute');
    this.computeBtn.addEventListener('click', () => this.compute());
    this.progressOut = h('output', { id: 'region-progress', 'aria-live': 'polite' }, 'No map yet.');
    this.msg = h('div.notice', { id: 'region-msg', role: 'status' });
    this.el = h(
      'section.panel',
      { 'aria-label': 'Certified-region map settings' },
      h('p.hint', {}, 'Where the certificate holds over two parameters of the current configuration, everything else as configured: each cell is a bound computed by the server (Prop. 2.5, or the hull checks (4.26)–(4.27), (5.40)), not a simulation.'),
      this.axes.x.el,
      this.axes.y.el,
      h('div.field', {}, h('label', { for: nid }, 'resolution n (points per axis) ', this.nRange), this.nInput, this.errOut('n', `${nid}-err`)),
      h('div.field', {}, h('label', { for: gid }, 'γ of the certificates (Prop. 2.5) '), this.gammaSelect, this.gammaDoc),
      h('div.field', {}, h('label', { for: gvid }, 'fixed γ, 1/s'), this.gammaValue, this.errOut('gamma_per_s', `${gvid}-err`)),
      h('div.row', {}, this.computeBtn),
      this.progressOut,
      this.msg,
    );

    this.canvas = h('canvas', {
      id: 'region-map',
      width: 640,
      height: 480,
      role: 'img',
      tabindex: 0,
      'aria-label': 'Certified-region map: certified cells coloured by the guaranteed decay rate, uncertified cells grey, the certified boundary as a line; click a cell (or move with the arrow keys and press Enter) to load its values',
    });
    this.canvas.addEventListener('mousemove', (e) => this.hover(e));
    this.canvas.addEventListener('mouseleave', () => this.showReadout((this.cursor = null)));
    this.canvas.addEventListener('click', (e) => this.click(e));
    this.canvas.addEventListener('keydown', (e) => this.key(e));
    this.colorbar = h('canvas', { id: 'region-colorbar', width: 640, height: 48, role: 'img', 'aria-label': 'Colour bar of the decay rate' });
    this.legend = h('p.region-legend', { id: 'region-legend' });
    this.readout = h('p.region-readout', { id: 'region-readout', 'aria-live': 'polite' }, 'Move the cursor over the map to read a cell.');
    this.loaded = h('p', { id: 'region-loaded', 'aria-live': 'polite' });
    this.staleEl = h('p.notice', { id: 'region-stale', hidden: true }, 'The configuration has changed since this map was computed (beyond its two parameters): Compute again for a map of the new one.');
    this.plotsEl = h(
      'section.region-plots',
      { id: 'region-plots', 'aria-label': 'Certified-region map', hidden: true },
      h('h2', {}, 'Certified region ', h('span.bound-label', { id: 'region-bound-label' }, 'bound — computed guarantees, not simulations')),
      this.staleEl,
      this.canvas,
      this.colorbar,
      this.legend,
      this.readout,
      this.loaded,
    );
    // The marker follows the editor (a loaded cell, an undo).
    app.store.subscribe(() => {
      this.checkStale();
      this.scheduleDraw();
    });
    app.ev.on('theme', () => this.scheduleDraw());
  }

  /** Asks for the fields of the current configuration (when the tab is shown). */
  async show(): Promise<void> {
    try {
      const r = await regionFields(this.app.store.config);
      this.setNodes(r.n);
      this.setGammaModes(r);
      this.setFields(r.fields);
    } catch (e) {
      this.showError(toApiError(e).body);
    }
  }

  private axisForm(key: 'x' | 'y'): AxisForm {
    const ids = { field: nextId(`region-${key}-field`), lo: nextId(`region-${key}-lo`), hi: nextId(`region-${key}-hi`), scale: nextId(`region-${key}-scale`) };
    const field = h('select', { id: ids.field, 'data-region': `${key}.field`, 'aria-describedby': `${ids.field}-err` });
    const lo = h('input', { id: ids.lo, type: 'number', step: 'any', 'data-region': `${key}.lo`, 'aria-describedby': `${ids.lo}-err` });
    const hi = h('input', { id: ids.hi, type: 'number', step: 'any', 'data-region': `${key}.hi`, 'aria-describedby': `${ids.hi}-err` });
    const scale = h(
      'select',
      { id: ids.scale, 'data-region': `${key}.scale`, 'aria-describedby': `${ids.scale}-err` },
      h('option', { value: 'linear' }, 'linear'),
      h('option', { value: 'log' }, 'log'),
    );
    const range = h('span.hint.region-range', { 'data-region-range': key });
    field.addEventListener('change', () => this.prefill(key));
    scale.addEventListener('change', () => this.prefill(key, false));
    const el = h(
      'fieldset',
      { 'data-region-axis': key },
      h('legend', {}, `${key} axis`),
      h('div.field', {}, h('label', { for: ids.field }, 'parameter'), field, range, this.errOut(`${key}.field`, `${ids.field}-err`)),
      h(
        'div.row',
        {},
        h('div.field', {}, h('label', { for: ids.lo }, 'from'), lo, this.errOut(`${key}.lo`, `${ids.lo}-err`)),
        h('div.field', {}, h('label', { for: ids.hi }, 'to'), hi, this.errOut(`${key}.hi`, `${ids.hi}-err`)),
        h('div.field', {}, h('label', { for: ids.scale }, 'scale'), scale, this.errOut(`${key}.scale`, `${ids.scale}-err`)),
      ),
    );
    return { field, lo, hi, scale, range, el };
  }

  private errOut(key: string, id: string): HTMLOutputElement {
    const out = h('output.err', { id, role: 'alert', hidden: true });
    this.errs.set(key, out);
    return out;
  }

  /** The resolution's range and default, from the server (the default filled in once). */
  private setNodes(n: RegionFields['n']): void {
    this.nInput.min = String(n.min);
    this.nInput.max = String(n.max);
    this.nInput.placeholder = `default ${n.default}`;
    setText(this.nRange, `${n.min} … ${n.max}, default ${n.default}`);
    if (this.fields.length === 0 && this.nInput.value === '') this.nInput.value = String(n.default);
  }

  /** The γ modes and their default, from the server (the choice kept once made). */
  private setGammaModes(r: RegionFields): void {
    const was = this.gammaSelect.value;
    this.gammaSelect.replaceChildren(...r.gamma_modes.map((m) => h('option', { value: m.value, title: m.doc }, m.label)));
    this.gammaSelect.value = was !== '' && r.gamma_modes.some((m) => m.value === was) ? was : r.gamma_default;
    this.gammaValue.min = '0';
    this.gammaValue.max = String(r.gamma_per_s_max);
    this.gammaModes = r.gamma_modes;
    this.showGammaDoc();
  }

  private gammaModes: RegionFields['gamma_modes'] = [];

  private showGammaDoc(): void {
    const m = this.gammaModes.find((g) => g.value === this.gammaSelect.value);
    setText(this.gammaDoc, m ? m.doc : '');
    const fixed = this.gammaSelect.value === 'fixed';
    this.gammaValue.hidden = !fixed;
    const label = this.gammaValue.labels?.[0];
    if (label) label.hidden = !fixed;
  }

  private setFields(fields: RegionField[]): void {
    const first = this.fields.length === 0;
    this.fields = fields;
    this.computeBtn.disabled = fields.length === 0;
    if (fields.length === 0) this.msg.textContent = 'This controller has no certificate or hull check: there is nothing to map.';
    else if (first) this.msg.textContent = '';
    (['x', 'y'] as const).forEach((key, i) => {
      const a = this.axes[key];
      const was = a.field.value;
      a.field.replaceChildren(...fields.map((f) => h('option', { value: f.field }, `${f.label} (${f.field})`)));
      if (fields.some((f) => f.field === was)) a.field.value = was;
      else a.field.value = fields[Math.min(i, fields.length - 1)]?.field ?? '';
      if (first || a.field.value !== was) this.prefill(key);
      else this.showRange(key);
    });
  }

  private field(key: 'x' | 'y'): RegionField | undefined {
    return this.fields.find((f) => f.field === this.axes[key].field.value);
  }

  /** lo/hi around the configured value within the field's range; the scale the field suggests (unless kept). */
  private prefill(key: 'x' | 'y', setScale = true): void {
    const f = this.field(key);
    const a = this.axes[key];
    if (!f) return;
    if (setScale) a.scale.value = f.log ? 'log' : 'linear';
    const [lo, hi] = initialRange(f, a.scale.value as RegionScale);
    a.lo.value = String(lo);
    a.hi.value = String(hi);
    this.showRange(key);
  }

  private showRange(key: 'x' | 'y'): void {
    const f = this.field(key);
    setText(this.axes[key].range, f ? `range ${f.min} … ${f.max}${f.unit ? ` ${f.unit}` : ''}${f.log ? ', log' : ''}; configured ${f.value}` : '');
  }

  private clearErrors(): void {
    for (const out of this.errs.values()) {
      out.textContent = '';
      out.hidden = true;
      out.parentElement?.querySelector('input, select')?.removeAttribute('aria-invalid');
    }
    this.msg.textContent = '';
  }

  /** A server error next to the control it names (else in the message line). */
  private showError(e: ApiErrorBody): void {
    const text = e.allowed && !e.message.includes(e.allowed) ? `${e.message} (allowed: ${e.allowed})` : e.message;
    const key = e.field ? matchField(e.field, this.errs.keys()) : undefined;
    const out = key ? this.errs.get(key) : undefined;
    if (out) {
      out.textContent = text;
      out.hidden = false;
      out.parentElement?.querySelector('input, select')?.setAttribute('aria-invalid', 'true');
    }
    this.msg.textContent = `The server refused the map${e.field ? ` (field ${e.field})` : ''}: ${text}`;
    this.progressOut.textContent = 'No map: the request was refused.';
    this.progressOut.dataset.status = 'error';
  }

  /** Sends the map request for the current configuration (a running map is cancelled). */
  compute(): void {
    this.clearErrors();
    const axis = (key: 'x' | 'y') => {
      const a = this.axes[key];
      return { field: a.field.value, lo: a.lo.valueAsNumber, hi: a.hi.valueAsNumber, scale: a.scale.value as RegionScale };
    };
    const n = this.nInput.value.trim() === '' ? undefined : this.nInput.valueAsNumber;
    if (!this.stream) {
      const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
      this.stream = new RegionStream(`${proto}//${location.host}/api/region/ws`, (m) => this.onMessage(m), (reason) => {
        if (this.map && !this.map.done) this.msg.textContent = reason;
      });
    }
    this.requested = this.app.store.config;
    if (this.map) this.plotsEl.dataset.state = 'pending';
    this.progressOut.textContent = 'Asking the server…';
    this.progressOut.dataset.status = 'running';
    const gamma = (this.gammaSelect.value || undefined) as RegionRequest['gamma'];
    const fixed = gamma === 'fixed' ? { gamma_per_s: this.gammaValue.valueAsNumber } : {};
    this.stream.request({ config: this.app.store.config, x: axis('x'), y: axis('y'), ...(n === undefined ? {} : { n }), ...(gamma ? { gamma } : {}), ...fixed });
  }

  private onMessage(m: RegionMessage): void {
    if (m.type === 'error') {
      this.showError(m.error);
      return;
    }
    if (m.type === 'start') {
      this.map = { x: m.x, y: m.y, ax: axisMap(m.x), ay: axisMap(m.y), grid: new RegionGrid(m.n), contour: [], current: m.current, controller: m.controller, gamma: m.gamma, method: m.method, done: false };
      this.cursor = null;
      this.plotsEl.hidden = false;
      this.plotsEl.dataset.state = 'running';
      this.checkStale();
      this.progressOut.textContent = `0 / ${m.total_cells} cells`;
    } else if (this.map) {
      const s = this.map;
      if (m.type === 'cells') {
        s.grid.add(m.cells, m.stride);
        this.progressOut.textContent = `${m.done_cells} / ${m.total_cells} cells · level ${m.level} (stride ${m.stride})`;
      } else if (m.type === 'level') {
        s.contour = m.contour;
        this.plotsEl.dataset.level = String(m.level);
      } else if (m.type === 'done') {
        const map = m;
        s.grid.add(map.cells, 1);
        s.contour = map.contour;
        s.current = map.current;
        s.done = true;
        this.plotsEl.dataset.state = 'done';
        this.progressOut.dataset.status = 'done';
        const errors = map.counts.errors ? `, ${map.counts.errors} without an answer` : '';
        this.progressOut.textContent = `${map.counts.cells} cells, ${map.counts.certified} certified${errors} · ${map.elapsed_ms.toFixed(0)} ms on the server · ${map.method} (bound)`;
      }
    }
    this.scheduleDraw();
  }

  /** Whether the editor differs from the map's configuration in more than the map's two fields. */
  private checkStale(): void {
    const s = this.map;
    const req = this.requested;
    if (!s || !req) return;
    const c = this.app.store.config;
    const same = clone(req);
    const complete = (d: RunConfig, key: string) => this.complete(d, key, s.controller);
    for (const f of [s.x.field, s.y.field]) {
      const v = getPath(c, f);
      if (typeof v === 'number') writeField(same, f, v, complete);
    }
    this.staleEl.hidden = jsonEqual(same, c);
  }

  private scheduleDraw(): void {
    if (this.frame || !this.map) return;
    this.frame = requestAnimationFrame(() => {
      this.frame = 0;
      this.draw();
    });
  }

  /** The marker: the editor's value of each field (when it sets one), else the value the map was asked with. */
  private marker(s: Shown): { x: number; y: number } {
    const c = this.app.store.config;
    const gx = getPath(c, s.x.field);
    const gy = getPath(c, s.y.field);
    return { x: typeof gx === 'number' ? gx : s.current.x, y: typeof gy === 'number' ? gy : s.current.y };
  }

  private plotArea(): { left: number; top: number; w: number; hgt: number } {
    return { left: PAD.left, top: PAD.top, w: this.canvas.width - PAD.left - PAD.right, hgt: this.canvas.height - PAD.top - PAD.bottom };
  }

  /** Canvas pixel of a value pair. */
  private toPx(s: Shown, x: number, y: number): [number, number] {
    const p = this.plotArea();
    return [p.left + (cellCoord(x, s.ax) / s.ax.n) * p.w, p.top + p.hgt - (cellCoord(y, s.ay) / s.ay.n) * p.hgt];
  }

  /** Canvas pixel of a contour point (ends on lo or hi reach the map's edge), on the pixel grid so a 2 px line covers whole pixels. */
  private contourPx(s: Shown, x: number, y: number): [number, number] {
    const p = this.plotArea();
    return [Math.round(p.left + (contourCoord(x, s.ax) / s.ax.n) * p.w), Math.round(p.top + p.hgt - (contourCoord(y, s.ay) / s.ay.n) * p.hgt)];
  }

  private draw(): void {
    const s = this.map;
    const ctx = this.canvas.getContext('2d');
    if (!s || !ctx) return;
    const dark = this.app.dark;
    const fg = dark ? '#e6e6e6' : '#1a1a1a';
    const { left, top, w, hgt } = this.plotArea();
    ctx.fillStyle = dark ? '#15171a' : '#ffffff';
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    const n = s.grid.n;
    const cw = w / n;
    const ch = hgt / n;
    const ext = decayScale(s.grid.computed);
    for (const b of s.grid.blocks()) {
      ctx.fillStyle = cellColor(b.cell, ext);
      // Whole pixels, rounded outwards, so no seams show between blocks.
      const x0 = Math.floor(left + b.x0 * cw);
      const x1 = Math.ceil(left + b.x1 * cw);
      const y0 = Math.floor(top + hgt - b.y1 * ch);
      const y1 = Math.ceil(top + hgt - b.y0 * ch);
      ctx.fillRect(x0, y0, x1 - x0, y1 - y0);
    }
    // The certified boundary (the server's contour of the finest complete level).
    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, w, hgt);
    ctx.clip();
    ctx.strokeStyle = dark ? '#ffffff' : '#000000';
    ctx.lineWidth = 2;
    ctx.beginPath();
    for (const seg of s.contour) {
      const [a, b] = seg.map(([x, y]) => this.contourPx(s, x, y));
      if (!a || !b) continue;
      ctx.moveTo(a[0], a[1]);
      ctx.lineTo(b[0], b[1]);
    }
    ctx.stroke();
    // The current values: a ring with a cross.
    const m = this.marker(s);
    const [mx, my] = this.toPx(s, m.x, m.y);
    ctx.lineWidth = 2;
    ctx.strokeStyle = dark ? '#000000' : '#ffffff';
    ctx.beginPath();
    ctx.arc(mx, my, 8, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.strokeStyle = '#D55E00';
    ctx.beginPath();
    ctx.arc(mx, my, 6, 0, 2 * Math.PI);
    ctx.moveTo(mx - 11, my);
    ctx.lineTo(mx + 11, my);
    ctx.moveTo(mx, my - 11);
    ctx.lineTo(mx, my + 11);
    ctx.stroke();
    // The read-out's cell.
    if (this.cursor) {
      ctx.strokeStyle = fg;
      ctx.lineWidth = 1;
      ctx.setLineDash([3, 2]);
      ctx.strokeRect(Math.round(left + this.cursor.ix * cw) + 0.5, Math.round(top + hgt - (this.cursor.iy + 1) * ch) + 0.5, Math.round(cw) - 1, Math.round(ch) - 1);
      ctx.setLineDash([]);
    }
    ctx.restore();
    this.canvas.dataset.marker = `${mx.toFixed(1)},${my.toFixed(1)}`;
    this.drawAxes(ctx, s, fg);
    this.drawColorbar(ext, fg, dark);
    setText(
      this.legend,
      `colour: the guaranteed decay rate ρ3/(2ρ2) (1/s, a bound) of certified cells${ext ? ` from ${ext.min.toPrecision(3)} (purple) to ${ext.max.toPrecision(3)} (yellow)${ext.log ? ', log scale' : ''}` : ''}; grey: not certified; line: the certified boundary; orange cross: the editor's values. ${gammaText(s)}. ${s.grid.count} of ${n * n} cells computed${s.done ? '' : ' so far (each drawn over the cells nearest to it until finer ones arrive)'}.`,
    );
  }

  private drawAxes(ctx: CanvasRenderingContext2D, s: Shown, fg: string): void {
    const { left, top, w, hgt } = this.plotArea();
    ctx.strokeStyle = fg;
    ctx.fillStyle = fg;
    ctx.lineWidth = 1;
    ctx.strokeRect(left + 0.5, top + 0.5, w - 1, hgt - 1);
    ctx.font = '12px system-ui, sans-serif';
    const [x0, x1] = axisSpan(s.ax);
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (const t of ticks(x0, x1, s.ax.scale)) {
      const [px] = this.toPx(s, t, s.y.lo);
      ctx.beginPath();
      ctx.moveTo(px, top + hgt);
      ctx.lineTo(px, top + hgt + 5);
      ctx.stroke();
      ctx.fillText(tickLabel(t), px, top + hgt + 7);
    }
    ctx.fillText(axisTitle(s.x), left + w / 2, top + hgt + 26);
    const [y0, y1] = axisSpan(s.ay);
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (const t of ticks(y0, y1, s.ay.scale)) {
      const [, py] = this.toPx(s, s.x.lo, t);
      ctx.beginPath();
      ctx.moveTo(left, py);
      ctx.lineTo(left - 5, py);
      ctx.stroke();
      ctx.fillText(tickLabel(t), left - 7, py);
    }
    ctx.save();
    ctx.translate(16, top + hgt / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.fillText(axisTitle(s.y), 0, 0);
    ctx.restore();
  }

  private drawColorbar(ext: ColourScale | null, fg: string, dark: boolean): void {
    const c = this.colorbar;
    const ctx = c.getContext('2d');
    if (!ctx) return;
    ctx.fillStyle = dark ? '#15171a' : '#ffffff';
    ctx.fillRect(0, 0, c.width, c.height);
    const { left, w } = this.plotArea();
    for (let i = 0; i < w; i++) {
      ctx.fillStyle = ramp(i / (w - 1));
      ctx.fillRect(left + i, 2, 1, 12);
    }
    ctx.fillStyle = fg;
    ctx.font = '11px system-ui, sans-serif';
    ctx.textBaseline = 'top';
    const label = (t: number) => (ext ? scaleValue(t, ext).toPrecision(3) : '—');
    ctx.textAlign = 'left';
    ctx.fillText(label(0), left, 17);
    ctx.textAlign = 'right';
    ctx.fillText(label(1), left + w, 17);
    ctx.textAlign = 'center';
    ctx.fillText(label(0.25), left + w / 4, 17);
    ctx.fillText(label(0.75), left + (3 * w) / 4, 17);
    ctx.fillText(`decay rate ρ3/(2ρ2), 1/s (bound)${ext?.log ? ', log scale' : ''}`, left + w / 2, 32);
  }

  /** The cell under a mouse event. */
  private cellAt(e: MouseEvent): { ix: number; iy: number } | null {
    const s = this.map;
    if (!s) return null;
    const r = this.canvas.getBoundingClientRect();
    const px = ((e.clientX - r.left) / r.width) * this.canvas.width;
    const py = ((e.clientY - r.top) / r.height) * this.canvas.height;
    const { left, top, w, hgt } = this.plotArea();
    const ix = Math.floor(((px - left) / w) * s.grid.n);
    const iy = Math.floor(((top + hgt - py) / hgt) * s.grid.n);
    return ix >= 0 && iy >= 0 && ix < s.grid.n && iy < s.grid.n ? { ix, iy } : null;
  }

  /** Where cell (ix, iy)'s centre is drawn, in CSS pixels from the canvas's corner (for tests). */
  cellPosition(ix: number, iy: number): { x: number; y: number } | null {
    const s = this.map;
    const vx = s?.x.values[ix];
    const vy = s?.y.values[iy];
    if (!s || vx === undefined || vy === undefined) return null;
    const [px, py] = this.toPx(s, vx, vy);
    const r = this.canvas.getBoundingClientRect();
    return { x: (px / this.canvas.width) * r.width, y: (py / this.canvas.height) * r.height };
  }

  /** Where the middle of contour segment `i` is drawn, in CSS pixels from the canvas's corner (for tests). */
  contourPosition(i: number): { x: number; y: number } | null {
    const s = this.map;
    const seg = s?.contour[i];
    if (!s || !seg) return null;
    const a = this.contourPx(s, seg[0][0], seg[0][1]);
    const b = this.contourPx(s, seg[1][0], seg[1][1]);
    const r = this.canvas.getBoundingClientRect();
    return { x: ((a[0] + b[0]) / 2 / this.canvas.width) * r.width, y: ((a[1] + b[1]) / 2 / this.canvas.height) * r.height };
  }

  private hover(e: MouseEvent): void {
    this.cursor = this.cellAt(e);
    this.showReadout(this.cursor);
  }

  /** Arrow keys move the read-out's cell, Enter or Space loads it. */
  private key(e: KeyboardEvent): void {
    const s = this.map;
    if (!s) return;
    const n = s.grid.n;
    const c = this.cursor ?? { ix: Math.floor(n / 2), iy: Math.floor(n / 2) };
    const d: Record<string, [number, number]> = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
    const step = d[e.key];
    if (step) {
      this.cursor = { ix: Math.min(n - 1, Math.max(0, c.ix + step[0])), iy: Math.min(n - 1, Math.max(0, c.iy + step[1])) };
      this.showReadout(this.cursor);
    } else if (e.key === 'Enter' || e.key === ' ') {
      this.cursor = c;
      this.load(c.ix, c.iy);
    } else return;
    e.preventDefault();
  }

  private showReadout(at: { ix: number; iy: number } | null): void {
    const s = this.map;
    this.scheduleDraw();
    if (!s || !at) {
      this.readout.textContent = 'Move the cursor over the map to read a cell.';
      delete this.readout.dataset.cell;
      return;
    }
    const vx = s.x.values[at.ix]!;
    const vy = s.y.values[at.iy]!;
    const c = s.grid.shown(at.ix, at.iy);
    const head = `${s.x.label} = ${fmt(vx)}${unitText(s.x)}, ${s.y.label} = ${fmt(vy)}${unitText(s.y)}`;
    this.readout.dataset.cell = `${at.ix},${at.iy}`;
    if (!c) {
      this.readout.textContent = `${head}: not computed yet`;
      return;
    }
    const own = c.ix === at.ix && c.iy === at.iy;
    this.readout.textContent = `${head}: ${describeCell(c)}${own ? '' : ` — not computed yet; shown: the nearest computed cell (${fmt(c.x)}, ${fmt(c.y)})`}`;
  }

  private click(e: MouseEvent): void {
    const s = this.map;
    const at = this.cellAt(e);
    if (!s || !at) return;
    this.load(at.ix, at.iy);
  }

  /** Loads cell (ix, iy)'s two values into the editor: one undo step. */
  load(ix: number, iy: number): void {
    const s = this.map;
    const vx = s?.x.values[ix];
    const vy = s?.y.values[iy];
    if (!s || vx === undefined || vy === undefined) return;
    const writable = (field: string) => this.fields.find((f) => f.field === field)?.writable;
    const r = loadCell(
      this.app.store,
      { field: s.x.field, value: vx, writable: writable(s.x.field) },
      { field: s.y.field, value: vy, writable: writable(s.y.field) },
      (c, key) => this.complete(c, key, s.controller),
    );
    const said = [
      { a: s.x, v: vx },
      { a: s.y, v: vy },
    ].filter((q) => r.written.includes(q.a.field));
    const loaded = said.map((q) => `${q.a.label} = ${fmt(q.v)}${unitText(q.a)}`).join(', ');
    const skipped = r.skipped.length ? ` ${r.skipped.join(' and ')}: not a setting the configuration holds, not loaded.` : '';
    this.loaded.textContent = (r.written.length ? `Loaded into the editor: ${loaded} (one undo step).` : 'Nothing loaded.') + skipped;
    this.loaded.dataset.cell = `${ix},${iy}`;
  }

  /** The controller's gains written out in full (catalogue defaults for what the configuration leaves out). */
  private complete(c: RunConfig, key: string, kind: string): JsonObject | null {
    if (key !== 'controller' && key !== 'regular') return null;
    const info = this.app.controllers.find((i) => (key === 'regular' ? i.role === 'regular' : i.role !== 'regular' && i.kind === kind));
    return info ? fullGains(c, info) : null;
  }
}

function unitText(a: RegionAxisOut): string {
  return a.unit ? ` ${a.unit}` : '';
}

function axisTitle(a: RegionAxisOut): string {
  return `${a.label}${a.unit ? ` (${a.unit})` : ''}${a.scale === 'log' ? ', log scale' : ''}`;
}
