// Certified-region map state and data shaping (no DOM): the axes' value ↔
// position maps and ticks (linear or log), the progressive grid (each
// computed node drawn as the block of cells around it until finer levels
// fill in), the decay-rate colour scale, and the configuration edit that
// loads a cell's values. Every value comes from the server and is a bound.

import type { JsonObject, RunConfig } from '../api/types';
import type { RegionAxisOut, RegionCell, RegionScale } from '../api/region';
import { clone, parsePath } from './patch';
import { extent, ramp, unit, type Extent } from './sweep';
import type { ConfigStore } from './store';

// ---------- axes ----------

/** A map axis as drawn: `n` equal cells, node i at the centre of cell i. */
export interface AxisMap {
  lo: number;
  hi: number;
  scale: RegionScale;
  n: number;
}

function warp(v: number, scale: RegionScale): number {
  return scale === 'log' ? Math.log10(v) : v;
}

/** Where value `v` lies along the axis, in cells: node i is at i + 0.5, the axis runs 0..n. */
export function cellCoord(v: number, a: AxisMap): number {
  const lo = warp(a.lo, a.scale);
  const hi = warp(a.hi, a.scale);
  const t = a.n > 1 && hi !== lo ? (warp(v, a.scale) - lo) / (hi - lo) : 0.5;
  return a.n > 1 ? t * (a.n - 1) + 0.5 : t;
}

/** The value at cell coordinate `c` (the inverse of cellCoord). */
export function coordValue(c: number, a: AxisMap): number {
  const lo = warp(a.lo, a.scale);
  const hi = warp(a.hi, a.scale);
  const w = a.n > 1 ? lo + ((c - 0.5) / (a.n - 1)) * (hi - lo) : lo;
  return a.scale === 'log' ? 10 ** w : w;
}

/**
 * Where a contour point lies along the axis, in cells. The server's boundary
 * ends at the first and last node (it claims nothing beyond them); drawn
 * cells reach half a cell further, so an end on lo or hi goes to the edge.
 */
export function contourCoord(v: number, a: AxisMap): number {
  const c = cellCoord(v, a);
  if (c <= 0.5 + 1e-9) return 0;
  if (c >= a.n - 0.5 - 1e-9) return a.n;
  return c;
}

/** The value range the drawn axis spans (half a cell beyond lo and hi). */
export function axisSpan(a: AxisMap): [number, number] {
  return [coordValue(0, a), coordValue(a.n, a)];
}

/** Tick values inside [lo, hi]: 1-2-5 steps on a linear axis, decades (and 2, 5 within them when few) on a log one. */
export function ticks(lo: number, hi: number, scale: RegionScale, target = 5): number[] {
  if (!(hi > lo) || !Number.isFinite(lo) || !Number.isFinite(hi)) return [];
  if (scale === 'log' && lo > 0) {
    const d0 = Math.floor(Math.log10(lo));
    const d1 = Math.ceil(Math.log10(hi));
    const decades = Math.log10(hi / lo);
    const mult = decades <= 1.3 ? [1, 2, 3, 5] : decades <= 3 ? [1, 2, 5] : [1];
    const step = Math.max(1, Math.ceil((d1 - d0) / target));
    const out: number[] = [];
    for (let d = d0; d <= d1; d += mult.length > 1 ? 1 : step) {
      for (const m of mult) {
        const v = Number((m * 10 ** d).toPrecision(12));
        if (v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12)) out.push(v);
      }
    }
    return out;
  }
  const raw = (hi - lo) / (target + 1);
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = ([1, 2, 5, 10].find((m) => m * mag >= raw) ?? 10) * mag;
  const out: number[] = [];
  for (let k = Math.ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k++) out.push(Number((k * step).toPrecision(12)));
  return out;
}

/** A tick label: short, exponent form for very small or large values. */
export function tickLabel(v: number): string {
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e4 || a < 1e-2) return v.toExponential(0).replace('e+', 'e');
  return String(Number(v.toPrecision(3)));
}

/** The lo..hi a map starts with: around the configured value, inside the field's range. */
export function initialRange(f: { min: number; max: number; value: number }, scale: RegionScale): [number, number] {
  const v = f.value;
  let lo: number;
  let hi: number;
  if (scale === 'log' && v > 0) {
    lo = v / 4;
    hi = v * 4;
  } else {
    const d = Math.abs(v) / 2 || (f.max - f.min) / 2;
    lo = v - d;
    hi = v + d;
  }
  lo = Math.max(f.min, lo);
  hi = Math.min(f.max, hi);
  if (scale === 'log' && lo <= 0) lo = Math.min(hi, v) / 4;
  if (!(hi > lo)) return [f.min, f.max];
  const r = (x: number) => Number(x.toPrecision(3));
  return [r(lo), r(hi)];
}

// ---------- progressive grid ----------

/**
 * The span [c0, c1) (one axis, in cells) drawn for node `i` of stride `s`:
 * half a stride either side of the node's centre, the same edges as the
 * server's contour of that stride; the last node of the stride reaches the
 * end of the axis. The spans of one stride's nodes tile [0, n] (a cell whose
 * centre lies on an edge, halfway between two nodes, goes to the upper one).
 */
export function nodeSpan(i: number, s: number, n: number): [number, number] {
  const c0 = Math.max(0, i + 0.5 - s / 2);
  const c1 = i + s > n - 1 ? n : Math.min(n, i + 0.5 + s / 2);
  return [c0, c1];
}

/** A computed node as drawn: its span per axis, in cells. */
export interface Block {
  x0: number;
  x1: number;
  y0: number;
  y1: number;
  cell: RegionCell;
  stride: number;
}

/**
 * The cells of a map as they arrive, level by level (strides 16, 8, 4, 2, 1):
 * every computed node is drawn as the block of its stride's span, and finer
 * nodes (smaller strides) are drawn over coarser ones, until every cell is
 * its own node.
 */
export class RegionGrid {
  readonly n: number;
  /** The computed cell at each index (row-major, iy·n + ix), or null. */
  readonly computed: (RegionCell | null)[];
  /** The stride each computed cell arrived with (0: not computed). */
  private strideOf: Float64Array;
  private drawn: Block[] | null = null;
  count = 0;

  constructor(n: number) {
    this.n = n;
    this.computed = new Array<RegionCell | null>(n * n).fill(null);
    this.strideOf = new Float64Array(n * n);
  }

  /** Adds the cells of one batch, computed at `stride`. */
  add(cells: RegionCell[], stride: number): void {
    const n = this.n;
    for (const c of cells) {
      if (c.ix < 0 || c.iy < 0 || c.ix >= n || c.iy >= n) continue;
      const k = c.iy * n + c.ix;
      if (!this.computed[k]) this.count += 1;
      this.computed[k] = c;
      this.strideOf[k] = this.strideOf[k] ? Math.min(this.strideOf[k], stride) : stride;
    }
    this.drawn = null;
  }

  /** The blocks to draw, coarsest first: each finer block is drawn over the coarser ones. */
  blocks(): Block[] {
    if (this.drawn) return this.drawn;
    const out: Block[] = [];
    for (const [k, cell] of this.computed.entries()) {
      if (!cell) continue;
      const stride = this.strideOf[k]!;
      const [x0, x1] = nodeSpan(cell.ix, stride, this.n);
      const [y0, y1] = nodeSpan(cell.iy, stride, this.n);
      out.push({ x0, x1, y0, y1, cell, stride });
    }
    out.sort((a, b) => b.stride - a.stride);
    return (this.drawn = out);
  }

  /** The node drawn at cell (ix, iy): the cell itself once computed, else the nearest computed node standing for it. */
  shown(ix: number, iy: number): RegionCell | null {
    if (ix < 0 || iy < 0 || ix >= this.n || iy >= this.n) return null;
    const cx = ix + 0.5;
    const cy = iy + 0.5;
    const b = this.blocks();
    for (let k = b.length - 1; k >= 0; k--) {
      const q = b[k]!;
      if (q.x0 <= cx && cx < q.x1 && q.y0 <= cy && cy < q.y1) return q.cell;
    }
    return null;
  }
}

// ---------- colour ----------

/** Grey of a cell the certificate does not hold in. */
export const UNCERTIFIED = 'rgb(150,150,150)';

/** The decay rates' extent over the certified cells (null: none has one). */
export function decayExtent(cells: Iterable<RegionCell | null>): Extent | null {
  const v: number[] = [];
  for (const c of cells) if (c?.certified && c.decay_rate_per_s != null) v.push(c.decay_rate_per_s);
  return extent(v);
}

/** The colour scale of the decay rate: its extent, logarithmic when it spans a decade or more. */
export interface ColourScale extends Extent {
  log: boolean;
}

export function decayScale(cells: Iterable<RegionCell | null>): ColourScale | null {
  const e = decayExtent(cells);
  return e ? { ...e, log: e.min > 0 && e.max / e.min >= 10 } : null;
}

/** 0..1 of `v` on the scale (clamped). */
export function scaleUnit(v: number, s: ColourScale): number {
  if (!s.log) return unit(v, s);
  return unit(Math.log10(Math.max(v, s.min)), { min: Math.log10(s.min), max: Math.log10(s.max) });
}

/** The value at `t` ∈ [0, 1] of the scale (the colour bar's labels). */
export function scaleValue(t: number, s: ColourScale): number {
  return s.log ? s.min * (s.max / s.min) ** t : s.min + t * (s.max - s.min);
}

/** The colour of a cell: viridis of its decay rate ρ3/(2ρ2) on the scale when certified, grey when not. */
export function cellColor(c: RegionCell, s: ColourScale | null): string {
  if (!c.certified) return UNCERTIFIED;
  if (c.decay_rate_per_s == null || !s) return ramp(1);
  return ramp(scaleUnit(c.decay_rate_per_s, s));
}

// ---------- loading a cell into the editor ----------

/**
 * Writes `value` at a field path such as `controller.k_i[0]` of `config` (in
 * place), where the configuration holds a number: as the server patches a
 * map's fields, nothing is created. `complete(config, key)` gives the whole
 * member `key` when the configuration leaves parts of it to defaults (the
 * controller's gains from the catalogue), so that writing one component of a
 * vector keeps the others. False, with `config` unchanged, when the path holds
 * no number (a pseudo-field such as the inertia scale, which no setting of
 * the configuration holds).
 */
export function writeField(config: RunConfig, path: string, value: number, complete?: (config: RunConfig, key: string) => JsonObject | null): boolean {
  const keys = parsePath(path);
  const head = keys[0];
  if (typeof head !== 'string') return false;
  const root = config as unknown as Record<string, unknown>;
  const full = complete?.(config, head) ?? null;
  const holder = (start: unknown): Record<string | number, unknown> | null => {
    let cur = start;
    for (const k of keys.slice(1, -1)) {
      if (typeof cur !== 'object' || cur === null) return null;
      cur = (cur as Record<string | number, unknown>)[k];
    }
    const last = keys[keys.length - 1]!;
    if (typeof cur !== 'object' || cur === null || typeof (cur as Record<string | number, unknown>)[last] !== 'number') return null;
    return cur as Record<string | number, unknown>;
  };
  const member = keys.length === 1 ? root : (full ?? root[head]);
  const at = keys.length === 1 ? (typeof root[head] === 'number' ? root : null) : holder(member);
  if (!at) return false;
  if (full && keys.length > 1) root[head] = full;
  at[keys[keys.length - 1]!] = value;
  return true;
}

/**
 * Loads a cell's (x, y) into the editor as one undo step: the fields the
 * configuration holds (see writeField) and the server does not call
 * unwritable (`writable: false`); the others are returned as skipped.
 * Nothing changes when neither can be written.
 */
export function loadCell(
  store: ConfigStore,
  x: { field: string; value: number; writable?: boolean },
  y: { field: string; value: number; writable?: boolean },
  complete?: (config: RunConfig, key: string) => JsonObject | null,
): { written: string[]; skipped: string[] } {
  const draft = clone(store.config);
  const written: string[] = [];
  const skipped: string[] = [];
  for (const f of [x, y]) (f.writable !== false && writeField(draft, f.field, f.value, complete) ? written : skipped).push(f.field);
  if (written.length) store.set(draft, { label: `region cell ${[x, y].map((f) => `${f.field} = ${fmt(f.value)}`).join(', ')}` });
  return { written, skipped };
}

/** An axis as the map draws it, from the server's axis. */
export function axisMap(a: RegionAxisOut): AxisMap {
  return { lo: a.lo, hi: a.hi, scale: a.scale, n: a.values.length };
}

// ---------- read-out ----------

/** A number as the read-out shows it (4 significant digits). */
export function fmt(v: number): string {
  return Number(v.toPrecision(4)).toString();
}

/** A cell's certificate in words; every number a bound. */
export function describeCell(c: RegionCell): string {
  const parts: string[] = [];
  if (c.error) return `no answer (bound): ${c.error}`;
  if (c.certified) {
    parts.push('certified (bound)');
    if (c.decay_rate_per_s != null) parts.push(`decay rate ρ3/(2ρ2) = ${fmt(c.decay_rate_per_s)} 1/s`);
    if (c.rho_bound_rad != null) parts.push(`ρ_bound (3.2) = ${fmt(c.rho_bound_rad)} rad`);
    if (c.margin != null) parts.push(`margin ${fmt(c.margin)}`);
  } else {
    parts.push('not certified (bound)');
    if (c.margin != null) parts.push(`margin t = ${fmt(c.margin)}`);
    if (c.binding_block) parts.push(`binding block ${c.binding_block}`);
  }
  return parts.join(' · ');
}
