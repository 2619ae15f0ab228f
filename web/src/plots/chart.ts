// Chart engine: a thin lifecycle around uPlot (setData, setDecor, destroy)
// plus a group that links cursors, x zoom and a scrub-time marker across
// charts. Content (which columns, colours) lives in defs.ts and the views.

import uPlot from 'uplot';
import type { Aligned, Band } from './data';
import { OnScreen } from '../ui/visible';

export interface SeriesStyle {
  label: string;
  stroke: string;
  dash?: number[];
  /**
   * CSS pixels (default 1). At one device pixel or less a software
   * rasteriser strokes a hairline, about 4× cheaper than a 1.5 px outline
   * (measured: 412 → 106 ms of Skia drawPath over eleven edits with four plots in view).
   */
  width?: number;
}

export interface ChartSpec {
  title: string;
  unit: string;
  series: SeriesStyle[];
  text: string;
  grid: string;
  /** Series (after x) listed in the legend; the rest (ghost, pins) are explained once outside the chart. */
  legendCount?: number;
}

export interface Decor {
  bands: Band[];
  bandColors: Record<string, string>;
  /** Fill below y = 0 with this colour. */
  ground?: string;
  /** Rows of [start, end] spans marked along the bottom (e.g. rotor saturation). */
  flags?: { label: string; color: string; spans: [number, number][] }[];
}

/** Links charts: cursor, x zoom, scrub time, click-to-scrub. */
export class ChartGroup {
  readonly key: string;
  readonly charts = new Set<Chart>();
  /** Scrubbed time, s (NaN: none). */
  scrub = NaN;
  /** x zoom shared by every chart, or null for the full range. */
  zoom: { min: number; max: number } | null = null;
  private syncing = false;
  onScrub: ((t: number) => void) | null = null;

  constructor(key: string) {
    this.key = key;
  }

  setScrub(t: number): void {
    this.scrub = t;
    for (const c of this.charts) c.redrawOverlay();
  }

  /** Called by a chart when the user zoomed it. */
  zoomed(from: Chart, min: number, max: number, full: boolean): void {
    if (this.syncing) return;
    this.zoom = full ? null : { min, max };
    this.syncing = true;
    for (const c of this.charts) if (c !== from) c.applyZoom(this.zoom);
    this.syncing = false;
  }

  resetZoom(): void {
    this.zoom = null;
    this.syncing = true;
    for (const c of this.charts) c.applyZoom(null);
    this.syncing = false;
  }
}

export class Chart {
  readonly el: HTMLElement;
  private u: uPlot | null = null;
  private spec: ChartSpec;
  private decor: Decor = { bands: [], bandColors: {} };
  private data: Aligned = [[]];
  private group: ChartGroup;
  private signature = '';
  private fullRange: [number, number] = [0, 1];
  private ro: ResizeObserver;
  private screen: OnScreen;
  /** Drawing deferred while off screen: new data (or zoom), or only the overlay (scrub marker). */
  private pending: 'data' | 'redraw' | null = null;
  /** Runs when the chart scrolls into view, before deferred drawing (the owner refreshes stale content). */
  onShow: (() => void) | null = null;

  constructor(parent: HTMLElement, spec: ChartSpec, group: ChartGroup) {
    this.el = document.createElement('figure');
    this.el.className = 'chart';
    parent.appendChild(this.el);
    this.spec = spec;
    this.group = group;
    group.charts.add(this);
    this.ro = new ResizeObserver(() => this.resize());
    this.ro.observe(this.el);
    this.screen = new OnScreen(this.el, () => {
      this.onShow?.();
      this.sync();
    });
  }

  /** On screen or near it; off-screen charts defer their drawing until shown. */
  get onScreen(): boolean {
    return this.screen.visible;
  }

  /** Draws whatever was deferred, on screen or not (tests and exports read the drawn data). */
  sync(): void {
    const p = this.pending;
    this.pending = null;
    if (!this.u || !p) return;
    if (p === 'data') {
      this.u.setData(this.data, this.group.zoom === null);
      if (this.group.zoom) this.applyZoom(this.group.zoom);
    } else this.u.redraw(false, false);
  }

  /** Replaces series styles (rebuilds the uPlot instance only if the layout changed). */
  setSpec(spec: ChartSpec): void {
    this.spec = spec;
    const sig = JSON.stringify(spec);
    if (sig !== this.signature) this.rebuild();
  }

  setDecor(decor: Decor): void {
    this.decor = decor;
  }

  /** Sets the data; keeps the group's zoom. */
  setData(data: Aligned): void {
    this.data = data;
    const x = data[0];
    this.fullRange = x.length ? [x[0]!, x[x.length - 1]!] : [0, 1];
    if (!this.u) {
      this.rebuild();
      return;
    }
    if (!this.onScreen) {
      this.pending = 'data';
      return;
    }
    this.pending = null;
    this.u.setData(data, this.group.zoom === null);
    if (this.group.zoom) this.applyZoom(this.group.zoom);
  }

  applyZoom(z: { min: number; max: number } | null): void {
    if (!this.u) return;
    if (!this.onScreen) {
      this.pending = 'data';
      return;
    }
    const r = z ?? { min: this.fullRange[0], max: this.fullRange[1] };
    this.u.setScale('x', r);
  }

  redrawOverlay(): void {
    if (!this.onScreen) this.pending ??= 'redraw';
    else this.u?.redraw(false, false);
  }

  /** Test hook and 3D link: the x value under pixel `left` (CSS px in the plotting area). */
  timeAt(left: number): number {
    return this.u ? this.u.posToVal(left, 'x') : NaN;
  }

  destroy(): void {
    this.ro.disconnect();
    this.screen.disconnect();
    this.group.charts.delete(this);
    this.u?.destroy();
    this.u = null;
    this.el.remove();
  }

  private size(): { width: number; height: number } {
    const w = Math.max(200, Math.floor(this.el.clientWidth || 400));
    return { width: w, height: Math.max(140, Math.min(220, Math.round(w * 0.36))) };
  }

  private resize(): void {
    if (!this.u) return;
    const s = this.size();
    if (s.width !== this.u.width || s.height !== this.u.height) this.u.setSize(s);
  }

  private rebuild(): void {
    this.signature = JSON.stringify(this.spec);
    this.u?.destroy();
    const spec = this.spec;
    const group = this.group;
    const opts: uPlot.Options = {
      ...this.size(),
      title: spec.title,
      pxAlign: 0,
      legend: { show: true, live: true },
      cursor: {
        sync: { key: group.key, setSeries: false },
        drag: { x: true, y: false, setScale: true },
        points: { show: false },
      },
      scales: {
        x: { time: false },
        // A flat signal (e.g. ω about an axis that does not turn) gets ±1 instead of uPlot's 0..100.
        y: { range: (_u, min, max) => (min === max ? [min - 1, max + 1] : uPlot.rangeNum(min, max, 0.1, true)) },
      },
      axes: [
        { stroke: spec.text, grid: { stroke: spec.grid }, ticks: { stroke: spec.grid }, label: 'time (s)', labelSize: 18, size: 36 },
        { stroke: spec.text, grid: { stroke: spec.grid }, ticks: { stroke: spec.grid }, label: spec.unit, labelSize: 18, size: 56 },
      ],
      series: [
        { label: 't (s)', value: (_u, v) => (v == null ? '–' : v.toFixed(3)) },
        ...spec.series.map(
          (s): uPlot.Series => ({
            label: s.label,
            stroke: s.stroke,
            width: s.width ?? 1,
            spanGaps: true,
            points: { show: false },
            value: (_u, v) => (v == null ? '–' : v.toPrecision(4)),
            ...(s.dash ? { dash: s.dash } : {}),
          }),
        ),
      ],
      hooks: {
        drawClear: [(u) => this.drawBands(u)],
        draw: [(u) => this.drawMarks(u)],
        setScale: [
          (u, key) => {
            if (key !== 'x') return;
            const { min, max } = u.scales.x ?? {};
            if (min == null || max == null) return;
            const full = Math.abs(min - this.fullRange[0]) < 1e-9 && Math.abs(max - this.fullRange[1]) < 1e-9;
            group.zoomed(this, min, max, full);
          },
        ],
      },
    };
    this.el.replaceChildren();
    this.u = new uPlot(opts, this.data, this.el);
    this.u.over.addEventListener('click', (ev) => {
      if (!this.u) return;
      const rect = this.u.over.getBoundingClientRect();
      const t = this.u.posToVal(ev.clientX - rect.left, 'x');
      group.setScrub(t);
      group.onScrub?.(t);
    });
    this.u.over.addEventListener('dblclick', () => group.resetZoom());
    if (spec.legendCount !== undefined) {
      this.u.root.querySelectorAll<HTMLElement>('.u-legend .u-series').forEach((row, i) => {
        if (i > spec.legendCount!) row.style.display = 'none';
      });
    }
    if (group.zoom) this.applyZoom(group.zoom);
  }

  private drawBands(u: uPlot): void {
    const ctx = u.ctx;
    const { left, top, width, height } = u.bbox;
    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, width, height);
    ctx.clip();
    for (const b of this.decor.bands) {
      const x0 = u.valToPos(b.start, 'x', true);
      const x1 = u.valToPos(b.end, 'x', true);
      ctx.fillStyle = this.decor.bandColors[b.phase] ?? 'transparent';
      ctx.fillRect(x0, top, x1 - x0, height);
    }
    if (this.decor.ground && u.scales.y?.min != null && u.scales.y.min < 0) {
      const y0 = u.valToPos(0, 'y', true);
      ctx.fillStyle = this.decor.ground;
      ctx.fillRect(left, y0, width, top + height - y0);
    }
    ctx.restore();
  }

  private drawMarks(u: uPlot): void {
    const ctx = u.ctx;
    const dpr = devicePixelRatio;
    const { left, top, width, height } = u.bbox;
    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, width, height);
    ctx.clip();
    ctx.font = `${Math.round(10 * dpr)}px system-ui, sans-serif`;
    // uPlot leaves its axis text alignment on the context.
    ctx.textAlign = 'left';
    ctx.textBaseline = 'alphabetic';
    ctx.fillStyle = this.spec.text;
    ctx.globalAlpha = 0.75;
    for (const b of this.decor.bands) {
      const x0 = u.valToPos(b.start, 'x', true);
      const x1 = u.valToPos(b.end, 'x', true);
      // Only where the label fits inside its band (narrow climbs stay unlabelled).
      if (x1 - x0 > ctx.measureText(b.label).width + 12 * dpr) ctx.fillText(b.label, x0 + 3 * dpr, top + 11 * dpr);
    }
    ctx.globalAlpha = 1;
    const rowH = 3 * dpr;
    (this.decor.flags ?? []).forEach((row, i) => {
      ctx.fillStyle = row.color;
      const y = top + height - (i + 1) * (rowH + dpr);
      for (const [s, e] of row.spans) {
        const x0 = u.valToPos(s, 'x', true);
        const x1 = Math.max(x0 + dpr, u.valToPos(e, 'x', true));
        ctx.fillRect(x0, y, x1 - x0, rowH);
      }
    });
    const t = this.group.scrub;
    if (Number.isFinite(t)) {
      const x = u.valToPos(t, 'x', true);
      ctx.strokeStyle = this.spec.text;
      ctx.lineWidth = dpr;
      ctx.setLineDash([2 * dpr, 2 * dpr]);
      ctx.beginPath();
      ctx.moveTo(x, top);
      ctx.lineTo(x, top + height);
      ctx.stroke();
    }
    ctx.restore();
  }
}
