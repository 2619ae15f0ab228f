// Maneuver editor: sub-rotations (axis picker, θ_g1..3, ω_max), the ω_d
// profile from POST /api/maneuvers/check with draggable handles, the
// feasibility results drawn where they bite, and live numbers.

import uPlot from 'uplot';
import type { App } from '../app';
import type { Json, ManeuverCheck, ProfileSegment, RunConfig, Setting, SettingsCatalog, SubRotation, Vec3 } from '../api/types';
import { api, toApiError } from '../api/http';
import { palette } from '../plots/defs';
import { fmtNum } from '../state/diff';
import { settingDefaults, settingTitle } from '../state/settings';
import { jsonEqual } from '../state/patch';
import { h, nextId } from '../ui/dom';
import { numberField, selectField, showFieldError } from '../ui/fields';
import { Panel } from './panel';
import { AXES, axisId, dragSegment, handlesFor, speedColumn, type Handle } from './profile';

const DEG = 180 / Math.PI;

/** A sub-rotation setting of the catalogue (undefined until it is loaded). */
function subRotationSetting(cat: SettingsCatalog | null, name: string): Setting | undefined {
  return cat?.sub_rotation.find((s) => s.name === name);
}

/** A real setting's unit and range as number-field options (none until the catalogue is loaded). */
function rangeOf(s: Setting | undefined): { unit?: string; min?: number; max?: number; minExclusive?: boolean } {
  return s?.type === 'real' ? { unit: s.unit, min: s.min, max: s.max, minExclusive: s.min_exclusive } : {};
}

/** The sub-rotation "Add" appends: the catalogue's defaults. */
export function defaultSubRotation(cat: SettingsCatalog): SubRotation | null {
  const d = settingDefaults(cat.sub_rotation);
  const isVec3 = (v: Json | undefined): v is Vec3 => Array.isArray(v) && v.length === 3 && v.every((x) => typeof x === 'number');
  const { axis, theta_g_rad: theta, omega_max_rad_s: w } = d;
  return isVec3(axis) && isVec3(theta) && typeof w === 'number' ? { axis: [...axis], theta_g_rad: [...theta], omega_max_rad_s: w } : null;
}

interface CheckInput {
  vehicle: RunConfig['vehicle'];
  maneuver: RunConfig['maneuver'];
  flight: RunConfig['flight'];
  gravity: number | undefined;
}

function checkInput(c: RunConfig): CheckInput {
  const g = c.plant?.gravity_m_s2;
  return { vehicle: c.vehicle, maneuver: c.maneuver, flight: c.flight, gravity: typeof g === 'number' ? g : undefined };
}

export class ManeuverPanel extends Panel {
  check: ManeuverCheck | null = null;
  private checkFor: CheckInput | null = null;
  private inFlight = false;
  private pending: CheckInput | null = null;
  private u: uPlot | null = null;
  private plotBox: HTMLElement;
  private handleLayer: HTMLElement;
  private numbers: HTMLElement;
  private checksEl: HTMLElement;
  private listEl: HTMLElement;
  private drag: { handle: Handle; seg: ProfileSegment; sub: SubRotation; el: HTMLElement } | null = null;
  private handles: { h: Handle; el: HTMLElement; dx: number; dy: number }[] = [];
  private ro: ResizeObserver;
  /** Profile checks answered (for the e2e fps/latency figures). */
  checks = 0;

  constructor(app: App) {
    super(app, h('section.panel', { 'aria-label': 'Maneuver editor', id: 'maneuver-panel' }));
    this.plotBox = h('div.profile-plot', { id: 'profile-plot' });
    this.handleLayer = h('div.handles');
    this.numbers = h('dl.numbers', { id: 'maneuver-numbers', 'aria-live': 'polite' });
    this.checksEl = h('ul.checks', { id: 'feasibility' });
    this.listEl = h('div.segments');
    this.el.append(
      h('h3', {}, 'ω_d(t) profile ', h('small', {}, '(from the server; drag the handles)')),
      this.plotBox,
      this.numbers,
      this.checksEl,
      this.listEl,
    );
    // The sub-rotation fields take their units and ranges from the catalogue.
    app.ev.on('catalog', () => {
      if (this.el.hidden) this.markStale();
      else this.rerender();
    });
    this.ro = new ResizeObserver(() => this.resize());
    this.ro.observe(this.plotBox);
    app.store.subscribe((c) => this.requestCheck(c));
    app.ev.on('theme', () => {
      this.u?.destroy();
      this.u = null;
      this.draw();
    });
    this.requestCheck(app.store.config);
  }

  render(): void {
    const c = this.app.store.config;
    const m = c.maneuver;
    const nameId = nextId('mname');
    const name = h('input', { id: nameId, type: 'text', value: m.name, 'data-field': 'maneuver.name' });
    name.addEventListener('input', () => this.edit((d) => (d.maneuver.name = name.value), { coalesce: 'maneuver.name', label: 'maneuver name' }));
    name.addEventListener('change', () => this.app.store.endGesture());
    const segs = m.segments.map((s, k) => this.segmentRow(s, k, m.segments.length));
    this.listEl.replaceChildren(
      h('div.field', {}, h('label', { for: nameId }, 'maneuver name'), name),
      ...segs,
      h(
        'button',
        {
          type: 'button',
          // The catalogue's default sub-rotation (GET /api/settings `sub_rotation`).
          disabled: !this.app.settings,
          onclick: () => {
            const seg = this.app.settings ? defaultSubRotation(this.app.settings) : null;
            if (seg) this.app.store.update((d) => d.maneuver.segments.push(seg), { label: 'add sub-rotation' });
          },
        },
        'Add sub-rotation',
      ),
    );
  }

  private segmentRow(s: SubRotation, k: number, n: number): HTMLElement {
    const p = `maneuver.segments[${k}]`;
    const id = axisId(s.axis);
    const opts = [...AXES.map((a) => ({ value: a.id, label: a.label })), { value: 'free', label: 'free unit vector' }];
    const set = (fn: (x: SubRotation) => void, key: string, final: boolean, label: string) => {
      this.edit((d) => {
        const seg = d.maneuver.segments[k];
        if (seg) fn(seg);
      }, { coalesce: `${p}.${key}`, label });
      if (final) this.app.store.endGesture();
    };
    const axisSel = selectField(`${p}.axis`, 'rotation axis', opts, id, (v) => {
      const a = AXES.find((x) => x.id === v);
      this.app.store.update((d) => {
        const seg = d.maneuver.segments[k];
        if (seg) seg.axis = a ? ([...a.v] as Vec3) : ([...seg.axis] as Vec3);
      }, { label: 'axis' });
      if (!a) this.rerender();
    });
    const free =
      id === 'free' || this.freeOpen.has(k)
        ? h(
            'div.axis-free',
            {},
            [0, 1, 2].map((i) =>
              numberField({
                path: `${p}.axis[${i}]`,
                label: `a_${i + 1}`,
                slider: false,
                value: s.axis[i] ?? 0,
                onValue: (v, final) => set((x) => (x.axis[i] = v), `axis${i}`, final, 'axis'),
              }),
            ),
          )
        : null;
    axisSel.querySelector('select')?.addEventListener('change', (e) => {
      if ((e.target as HTMLSelectElement).value === 'free') this.freeOpen.add(k);
      else this.freeOpen.delete(k);
    });
    // Units and ranges from the catalogue (GET /api/settings `sub_rotation`).
    const thetaSpec = subRotationSetting(this.app.settings, 'theta_g_rad');
    const wSpec = subRotationSetting(this.app.settings, 'omega_max_rad_s');
    const theta = [0, 1, 2].map((i) =>
      numberField({
        path: `${p}.theta_g_rad[${i}]`,
        label: `θ_g${i + 1}${['', ' (plateau)', ''][i]}`,
        ...rangeOf(thetaSpec),
        value: s.theta_g_rad[i] ?? 0,
        title: [`${fmtNum((s.theta_g_rad[i] ?? 0) * DEG)} deg`, thetaSpec ? settingTitle(thetaSpec, thetaSpec.default) : ''].filter(Boolean).join('; '),
        onValue: (v, final) => set((x) => (x.theta_g_rad[i] = v), `theta${i}`, final, `θ_g${i + 1}`),
      }),
    );
    const wmax = numberField({
      path: `${p}.omega_max_rad_s`,
      label: wSpec?.label ?? 'omega_max_rad_s',
      ...rangeOf(wSpec),
      title: wSpec ? settingTitle(wSpec, wSpec.default) : undefined,
      value: s.omega_max_rad_s,
      onValue: (v, final) => set((x) => (x.omega_max_rad_s = v), 'wmax', final, 'ω_max'),
    });
    const total = s.theta_g_rad.reduce((a, b) => a + b, 0);
    return h(
      'fieldset.segment',
      { 'data-segment': k },
      h('legend', {}, `Sub-rotation ${k + 1} — ${fmtNum(total * DEG)}° in total`),
      axisSel,
      free,
      theta,
      wmax,
      h(
        'div.row',
        {},
        h('button.small', { type: 'button', disabled: k === 0, onclick: () => this.move(k, -1), 'aria-label': `Move sub-rotation ${k + 1} up` }, 'up'),
        h('button.small', { type: 'button', disabled: k === n - 1, onclick: () => this.move(k, 1), 'aria-label': `Move sub-rotation ${k + 1} down` }, 'down'),
        h(
          'button.small',
          {
            type: 'button',
            disabled: n === 1,
            onclick: () => this.app.store.update((d) => d.maneuver.segments.splice(k, 1), { label: 'remove sub-rotation' }),
            'aria-label': `Remove sub-rotation ${k + 1}`,
          },
          'remove',
        ),
      ),
    );
  }

  private freeOpen = new Set<number>();

  private move(k: number, dir: number): void {
    this.app.store.update((d) => {
      const s = d.maneuver.segments;
      const [x] = s.splice(k, 1);
      if (x) s.splice(k + dir, 0, x);
    }, { label: 'reorder sub-rotations' });
  }

  // ---- server check, latest wins ----

  private requestCheck(c: RunConfig): void {
    const input = checkInput(c);
    if (this.checkFor && jsonEqual(input, this.checkFor)) return;
    this.pending = input;
    void this.pump();
  }

  private async pump(): Promise<void> {
    if (this.inFlight || !this.pending) return;
    const input = this.pending;
    this.pending = null;
    this.inFlight = true;
    this.checkFor = input;
    try {
      const res = await api.checkManeuver(input.vehicle, input.maneuver, input.flight, input.gravity);
      this.check = res;
      this.checks += 1;
      this.draw();
    } catch (e) {
      const err = toApiError(e);
      const f = err.field ? (err.field.startsWith('maneuver') || err.field.startsWith('vehicle') || err.field.startsWith('flight') ? err.field : `maneuver.${err.field}`) : '';
      if (!f || !showFieldError(f, err.message)) this.checksEl.replaceChildren(h('li.fail', { role: 'alert' }, `maneuver check: ${err.message}`));
    } finally {
      this.inFlight = false;
      if (this.pending) void this.pump();
    }
  }

  // ---- drawing ----

  private size(): { width: number; height: number } {
    const w = Math.max(240, Math.floor(this.plotBox.clientWidth || 360));
    return { width: w, height: 200 };
  }

  private resize(): void {
    if (!this.u) return;
    const s = this.size();
    if (s.width !== this.u.width) this.u.setSize(s);
  }

  private draw(): void {
    const ch = this.check;
    if (!ch) return;
    const pr = ch.profile;
    const speed = speedColumn(pr.omega_d_rad_s);
    const data: uPlot.AlignedData = [pr.t_s, pr.omega_d_rad_s[0] ?? [], pr.omega_d_rad_s[1] ?? [], pr.omega_d_rad_s[2] ?? [], speed];
    if (!this.u) {
      const pal = palette(this.app.dark);
      const axis = { stroke: pal.text, grid: { stroke: pal.grid }, ticks: { stroke: pal.grid } };
      this.u = new uPlot(
        {
          ...this.size(),
          cursor: { drag: { x: false, y: false }, points: { show: false } },
          legend: { show: true, live: false },
          scales: {
            x: { time: false },
            // Keep the gyro range in view: it is the ceiling ω_max should stay under.
            y: {
              range: (_u, min, max) => {
                const g = this.check?.report.checks.find((c) => c.check === 'gyro_range')?.limit;
                const hi = g !== undefined && Number.isFinite(g) ? Math.max(max, g * 1.08) : max;
                const lo = Math.min(min, 0);
                return hi === lo ? [lo - 1, hi + 1] : [lo - 0.05 * (hi - lo), hi + 0.02 * (hi - lo)];
              },
            },
          },
          axes: [
            { ...axis, label: 'time in maneuver (s)', labelSize: 18, size: 36 },
            { ...axis, label: 'rad/s', labelSize: 18, size: 48 },
          ],
          series: [
            {},
            { label: 'ω_d,b1', stroke: pal.b1, width: 1.5 },
            { label: 'ω_d,b2', stroke: pal.b2, width: 1.5 },
            { label: 'ω_d,b3', stroke: pal.b3, width: 1.5 },
            { label: '|ω_d|', stroke: pal.ref, width: 1, dash: [4, 3] },
          ],
          hooks: {
            drawClear: [(u) => this.drawFeasibility(u, false)],
            draw: [(u) => this.drawFeasibility(u, true), () => this.placeHandles()],
          },
        },
        data,
        this.plotBox,
      );
      this.u.over.append(this.handleLayer);
    } else if (!this.drag) {
      this.u.setData(data);
    } else {
      // Keep the axes still while dragging so the handle stays under the pointer.
      this.u.setData(data, false);
      this.u.redraw(false, true);
    }
    this.buildHandles();
    this.renderNumbers();
  }

  /** Shading under the curves (over = false); gyro-range lines and labels on top (over = true). */
  private drawFeasibility(u: uPlot, over: boolean): void {
    const ch = this.check;
    if (!ch) return;
    const ctx = u.ctx;
    const { left, top, width, height } = u.bbox;
    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, width, height);
    ctx.clip();
    ctx.fillStyle = 'rgba(213,94,0,0.22)';
    for (const s of over ? [] : ch.profile.segments) {
      const [j0, j1, j2] = (s.joints_s[2] ?? 0) <= s.start_s && s.start_s > 0 ? s.joints_s.map((x) => x + s.start_s) : s.joints_s;
      const spans: [number, number][] = [];
      if ((s.peak_accel_rad_s2[0] ?? 0) > s.max_accel_rad_s2) spans.push([s.start_s, j0!]);
      if ((s.peak_accel_rad_s2[1] ?? 0) > s.max_accel_rad_s2) spans.push([j1!, j2!]);
      for (const [a, b] of spans) {
        const x0 = u.valToPos(a, 'x', true);
        const x1 = u.valToPos(b, 'x', true);
        ctx.fillRect(x0, top, x1 - x0, height);
      }
    }
    const gyro = ch.report.checks.find((c) => c.check === 'gyro_range');
    if (over && gyro && Number.isFinite(gyro.limit)) {
      const pal = palette(this.app.dark);
      ctx.strokeStyle = pal.sat;
      ctx.lineWidth = devicePixelRatio;
      ctx.setLineDash([6, 4]);
      for (const y of [gyro.limit, -gyro.limit]) {
        const py = u.valToPos(y, 'y', true);
        if (py < top || py > top + height) continue;
        ctx.beginPath();
        ctx.moveTo(left, py);
        ctx.lineTo(left + width, py);
        ctx.stroke();
        ctx.fillStyle = pal.sat;
        ctx.font = `${Math.round(10 * devicePixelRatio)}px system-ui, sans-serif`;
        ctx.textAlign = 'left';
        ctx.textBaseline = 'alphabetic';
        const label = `gyro range ±${fmtNum(gyro.limit)} ${gyro.unit}`;
        ctx.fillText(label, left + 4 * devicePixelRatio, py - 14 * devicePixelRatio < top ? py + 12 * devicePixelRatio : py - 3 * devicePixelRatio);
      }
    }
    ctx.restore();
  }

  private buildHandles(): void {
    const ch = this.check;
    if (!ch || this.drag) return;
    const hs = handlesFor(ch.profile.segments);
    this.handles = hs.map((hd) => {
      const el = h('div.handle', {
        role: 'slider',
        tabindex: 0,
        'aria-label': hd.label,
        'aria-valuenow': hd.kind === 'height' ? hd.w : hd.t,
        'data-handle': `${hd.segment}-${hd.kind}`,
        title: hd.label,
      });
      el.addEventListener('pointerdown', (e) => this.startDrag(e, hd, el));
      el.addEventListener('keydown', (e) => this.keyDrag(e, hd));
      return { h: hd, el, dx: 0, dy: 0 };
    });
    this.handleLayer.replaceChildren(...this.handles.map((x) => x.el));
    this.placeHandles();
  }

  private placeHandles(): void {
    const u = this.u;
    if (!u) return;
    // Handles that would sit on top of each other (no plateau: θ_g2 = 0) are
    // drawn a little apart; a drag subtracts that offset again.
    for (const hx of this.handles) {
      const { h: hd, el } = hx;
      if (this.drag?.el === el) continue;
      const x = u.valToPos(hd.t, 'x');
      const y = u.valToPos(hd.w, 'y');
      hx.dx = 0;
      hx.dy = 0;
      if (hd.kind === 'plateau-end' || hd.kind === 'height') {
        const start = this.handles.find((o) => o.h.segment === hd.segment && o.h.kind === 'accel');
        const gap = start ? x - u.valToPos(start.h.t, 'x') : 99;
        if (gap < 16) {
          if (hd.kind === 'plateau-end') hx.dx = 12;
          else hx.dy = -18;
        }
      }
      el.style.left = `${x + hx.dx}px`;
      el.style.top = `${y + hx.dy}px`;
    }
  }

  private startDrag(e: PointerEvent, hd: Handle, el: HTMLElement): void {
    const ch = this.check;
    const seg = ch?.profile.segments[hd.segment];
    const sub = this.app.store.config.maneuver.segments[hd.segment];
    if (!seg || !sub || !this.u) return;
    e.preventDefault();
    el.setPointerCapture(e.pointerId);
    el.classList.add('dragging');
    this.drag = { handle: hd, seg, sub, el };
    const off = this.handles.find((x) => x.el === el) ?? { dx: 0, dy: 0 };
    const move = (ev: PointerEvent) => {
      if (!this.u || !this.drag) return;
      const r = this.u.over.getBoundingClientRect();
      const x = Math.min(r.width, Math.max(0, ev.clientX - r.left));
      const y = Math.min(r.height, Math.max(0, ev.clientY - r.top));
      const t = this.u.posToVal(x - off.dx, 'x');
      const w = this.u.posToVal(y - off.dy, 'y');
      if (hd.kind === 'height') el.style.top = `${y}px`;
      else el.style.left = `${x}px`;
      const next = dragSegment(sub, seg, hd.kind, t, w);
      this.edit((d) => {
        d.maneuver.segments[hd.segment] = next;
      }, { coalesce: `drag-${hd.segment}-${hd.kind}`, label: 'profile handle' });
    };
    const up = () => {
      el.removeEventListener('pointermove', move);
      el.removeEventListener('pointerup', up);
      el.removeEventListener('pointercancel', up);
      el.classList.remove('dragging');
      this.drag = null;
      this.app.store.endGesture();
      this.rerender();
      // Axes were held still during the drag: rescale to the latest profile.
      this.draw();
    };
    el.addEventListener('pointermove', move);
    el.addEventListener('pointerup', up);
    el.addEventListener('pointercancel', up);
  }

  private keyDrag(e: KeyboardEvent, hd: Handle): void {
    const seg = this.check?.profile.segments[hd.segment];
    const sub = this.app.store.config.maneuver.segments[hd.segment];
    if (!seg || !sub) return;
    const sign = e.key === 'ArrowRight' || e.key === 'ArrowUp' ? 1 : e.key === 'ArrowLeft' || e.key === 'ArrowDown' ? -1 : 0;
    if (!sign) return;
    e.preventDefault();
    const next = dragSegment(sub, seg, hd.kind, hd.t + sign * 0.01, hd.w + sign * 0.5);
    this.app.store.update((d) => (d.maneuver.segments[hd.segment] = next), { label: 'profile handle' });
  }

  private renderNumbers(): void {
    const ch = this.check;
    if (!ch) return;
    const r = ch.report;
    const peak = Math.max(0, ...ch.profile.segments.map((s) => Math.max(...s.peak_accel_rad_s2)));
    const avail = Math.min(...ch.profile.segments.map((s) => s.max_accel_rad_s2));
    const alt = r.checks.find((c) => c.check === 'altitude');
    const item = (k: string, v: string, key: string) => [h('dt', {}, k), h('dd', { 'data-number': key }, v)];
    this.numbers.replaceChildren(
      ...item('total angle', `${fmtNum(r.total_angle_rad * DEG)}° (${fmtNum(r.total_angle_rad / (2 * Math.PI), 3)} turns)`, 'total'),
      ...item('duration', `${fmtNum(r.duration_s)} s`, 'duration'),
      ...item('peak ω̇_d', `${fmtNum(peak)} rad/s² (vehicle: ${fmtNum(avail)} rad/s²)`, 'peak'),
      ...item('lowest altitude (estimate)', `${fmtNum(r.min_altitude_estimate_m)} m${alt ? ` vs ${fmtNum(alt.limit)} ${alt.unit}` : ''}`, 'drop'),
    );
    this.checksEl.replaceChildren(
      h('li', { class: r.feasible ? 'ok' : 'fail' }, r.feasible ? 'Feasible (closed-form estimate)' : 'Not feasible (closed-form estimate)'),
      ...r.checks.map((c) =>
        h('li', { class: c.ok ? 'ok' : 'fail', 'data-check': c.check }, `${c.ok ? 'ok' : 'FAILS'} — ${c.check}${c.segment != null ? ` (sub-rotation ${c.segment + 1})` : ''}: ${c.message}`),
      ),
    );
  }
}
