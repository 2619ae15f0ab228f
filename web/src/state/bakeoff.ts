// The compare view's bake-off (POST /api/compare): request building with the
// server's limits (GET /api/settings `compare`) checked first, a small job state machine for the progress
// indication, and the table's cells; with `randomize` the Monte Carlo table
// over truth vehicles drawn from an uncertainty set, and the geometry of its
// distribution plot. Every figure is a simulation.

import type { BakeOff, BakeOffResult, CompareAnswer, CompareLimits, CompareRequest, JsonObject, MonteCarlo, Quantiles, RunConfig, Stats } from '../api/types';
import { fmtNum } from './diff';

export interface BakeoffOptions {
  /** Controller kinds; "current" means the editor's controller with its gains. */
  controllers: string[];
  runs: number;
  seed: number;
  plant: string;
  sensors: string;
  /** Monte Carlo: truth vehicles drawn from `uncertainty` (0 or absent: the seeded bake-off). */
  randomize?: number;
  /** A shipped uncertainty-set id (`compare.uncertainty_sets` of GET /api/settings). */
  uncertainty?: string;
}

/** A request, or the field at fault with the allowed range (as the server would say). */
export type Built = { ok: true; request: CompareRequest; simulations: number } | { ok: false; field: string; message: string };

/** "a, b or c" */
function orList(xs: readonly string[]): string {
  return xs.length <= 1 ? (xs[0] ?? '') : `${xs.slice(0, -1).join(', ')} or ${xs.at(-1)}`;
}

/** The request for `o`, checked first against the server's limits (`compare` of GET /api/settings). */
export function buildRequest(config: RunConfig, o: BakeoffOptions, limits: CompareLimits): Built {
  if (!Number.isInteger(o.runs) || o.runs < 1 || o.runs > limits.max_runs) {
    return { ok: false, field: 'runs', message: `runs: ${o.runs} is not allowed (allowed: 1 to ${limits.max_runs})` };
  }
  if (o.controllers.length < 1 || o.controllers.length > limits.max_controllers) {
    return { ok: false, field: 'controllers', message: `controllers: ${o.controllers.length} chosen (allowed: 1 to ${limits.max_controllers})` };
  }
  if (!Number.isInteger(o.seed) || o.seed < 0) {
    return { ok: false, field: 'seed', message: `seed: ${o.seed} is not allowed (allowed: an integer ≥ 0)` };
  }
  if (!limits.plants.includes(o.plant)) {
    return { ok: false, field: 'plant', message: `plant: ${o.plant} is not allowed (allowed: ${limits.plants.join(', ')})` };
  }
  if (!limits.sensors.includes(o.sensors)) {
    return { ok: false, field: 'sensors', message: `sensors: ${o.sensors} is not allowed (allowed: ${orList(limits.sensors)})` };
  }
  const controllers: (string | JsonObject)[] = o.controllers.map((c) => (c === 'current' && config.controller ? config.controller : c === 'current' ? 'linear' : c));
  const n = o.randomize ?? 0;
  if (n !== 0) {
    if (!Number.isInteger(n) || n < 0 || n > limits.max_randomize) {
      return { ok: false, field: 'randomize', message: `randomize: ${n} is not allowed (allowed: 0 for the seeded bake-off, or 1 to ${limits.max_randomize} truth vehicles)` };
    }
    if (n * controllers.length > limits.max_flights) {
      return { ok: false, field: 'randomize', message: `randomize: ${n} truth vehicles × ${controllers.length} controllers is too many (allowed: at most ${limits.max_flights} flights)` };
    }
    const set = o.uncertainty ?? limits.uncertainty_sets[0];
    if (set === undefined || !limits.uncertainty_sets.includes(set)) {
      return { ok: false, field: 'uncertainty', message: `uncertainty: ${set ?? '(none)'} is not allowed (allowed: ${orList(limits.uncertainty_sets)})` };
    }
    return {
      ok: true,
      request: { config, controllers, runs: o.runs, seed: o.seed, plant: o.plant, sensors: o.sensors, randomize: n, uncertainty: set },
      simulations: n * controllers.length,
    };
  }
  return {
    ok: true,
    request: { config, controllers, runs: o.runs, seed: o.seed, plant: o.plant, sensors: o.sensors },
    simulations: o.runs * controllers.length,
  };
}

/** Whether the answer is the Monte Carlo table (the request had `randomize`). */
export function isMonteCarlo(t: CompareAnswer): t is MonteCarlo {
  return 'draws' in t;
}

export type JobState =
  | { phase: 'idle' }
  | { phase: 'running'; simulations: number; startedMs: number }
  | { phase: 'done'; table: CompareAnswer; elapsedMs: number }
  | { phase: 'error'; message: string; field?: string };

/** One bake-off at a time; a newer start makes an older answer stale (dropped). */
export class BakeoffJob {
  state: JobState = { phase: 'idle' };
  private generation = 0;
  onChange: ((s: JobState) => void) | null = null;

  async start(built: Built, send: (r: CompareRequest) => Promise<CompareAnswer>, now: () => number = () => performance.now()): Promise<void> {
    if (!built.ok) {
      this.set({ phase: 'error', message: built.message, field: built.field });
      return;
    }
    const gen = ++this.generation;
    const t0 = now();
    this.set({ phase: 'running', simulations: built.simulations, startedMs: t0 });
    try {
      const table = await send(built.request);
      if (gen === this.generation) this.set({ phase: 'done', table, elapsedMs: now() - t0 });
    } catch (e) {
      if (gen !== this.generation) return;
      const body = (e as { body?: { message?: string; field?: string } }).body;
      const message = body?.message ?? (e instanceof Error ? e.message : String(e));
      this.set({ phase: 'error', message, ...(body?.field ? { field: body.field } : {}) });
    }
  }

  private set(s: JobState): void {
    this.state = s;
    this.onChange?.(s);
  }
}

/** "mean ± std [min, max]" with `digits` decimals. */
export function statCell(s: Stats, digits: number): string {
  return `${s.mean.toFixed(digits)} ± ${s.std.toFixed(digits)} [${s.min.toFixed(digits)}, ${s.max.toFixed(digits)}]`;
}

export interface BakeoffRow {
  controller: string;
  /** The gain set flown (`default`, `seed-style`, `formula`, `custom`) and where it comes from — the server's words. */
  gains: string;
  gainsSource: string;
  rho: string;
  change: string;
  rms: string;
  theta: string;
  lost: string;
  crashes: string;
  /** Lowest mean ρ of the table. */
  best: boolean;
}

export function bakeoffRows(t: BakeOff): BakeoffRow[] {
  const best = Math.min(...t.results.map((r) => r.rho_rad.mean));
  return t.results.map((r: BakeOffResult, i) => ({
    controller: r.controller,
    gains: r.gains,
    gainsSource: r.gains_source,
    rho: statCell(r.rho_rad, 4),
    change: i === 0 ? 'reference' : `${r.rho_change_pct > 0 ? '+' : ''}${fmtNum(r.rho_change_pct, 3)} %`,
    rms: statCell(r.rho_rms, 4),
    theta: statCell(r.theta_max_deg, 2),
    lost: statCell(r.altitude_lost_m, 3),
    crashes: `${r.crashes}/${r.runs}`,
    best: r.rho_rad.mean === best,
  }));
}

export interface MonteCarloRow {
  controller: string;
  gains: string;
  gainsSource: string;
  mean: string;
  p5: string;
  p50: string;
  p95: string;
  crashes: string;
  /** Lowest median ρ of the table. */
  best: boolean;
}

function q(x: Quantiles | null | undefined, k: keyof Quantiles): string {
  return x ? x[k].toFixed(4) : '–';
}

/** The Monte Carlo table's cells: ρ (2.75) over the flights that did not crash, and the crash rate. */
export function monteCarloRows(t: MonteCarlo): MonteCarloRow[] {
  const medians = t.results.map((r) => r.rho_rad?.p50 ?? Infinity);
  const best = Math.min(...medians);
  return t.results.map((r, i) => ({
    controller: r.controller,
    gains: r.gains,
    gainsSource: r.gains_source,
    mean: q(r.rho_rad, 'mean'),
    p5: q(r.rho_rad, 'p5'),
    p50: q(r.rho_rad, 'p50'),
    p95: q(r.rho_rad, 'p95'),
    crashes: `${r.crashes}/${r.flights} (${(100 * r.crash_rate).toFixed(0)} %)`,
    best: Number.isFinite(best) && medians[i] === best,
  }));
}

/** One controller's strip of the distribution plot: a dot per flight that did not crash, the p5–p95 bar and the median. */
export interface DistributionStrip {
  controller: string;
  /** Row centre, px. */
  y: number;
  dots: { x: number; y: number }[];
  /** p5, p50, p95 as x, px (absent when every flight crashed). */
  p5?: number;
  p50?: number;
  p95?: number;
  crashes: number;
}

export interface DistributionPlot {
  width: number;
  height: number;
  /** The ρ axis, rad: [min, max] mapped onto [left, width − right]. */
  domain: [number, number];
  left: number;
  right: number;
  ticks: { x: number; label: string }[];
  strips: DistributionStrip[];
}

/**
 * The geometry of the distribution plot: one row per controller, ρ of each
 * flight on a shared linear axis (the samples come from the server; nothing
 * is computed here but positions). Dots within a row are spread over a few
 * lanes by their draw index so that equal values stay visible.
 */
export function distributionPlot(t: MonteCarlo, width: number, rowHeight = 28): DistributionPlot {
  const left = 110;
  const right = 16;
  const all = t.results.flatMap((r) => r.rho_samples_rad.filter((x): x is number => typeof x === 'number'));
  let lo = all.length ? Math.min(...all) : 0;
  let hi = all.length ? Math.max(...all) : 1;
  if (hi - lo < 1e-12) {
    const pad = Math.max(Math.abs(hi) * 0.05, 1e-3);
    lo -= pad;
    hi += pad;
  }
  const span = width - left - right;
  const xOf = (v: number) => left + ((v - lo) / (hi - lo)) * span;
  const top = 8;
  const strips = t.results.map((r, i) => {
    const y = top + rowHeight * (i + 0.5);
    const dots = r.rho_samples_rad.flatMap((v, k) => (typeof v === 'number' ? [{ x: xOf(v), y: y + ((k % 5) - 2) * (rowHeight / 12) }] : []));
    const s: DistributionStrip = { controller: r.controller, y, dots, crashes: r.crashes };
    if (r.rho_rad) {
      s.p5 = xOf(r.rho_rad.p5);
      s.p50 = xOf(r.rho_rad.p50);
      s.p95 = xOf(r.rho_rad.p95);
    }
    return s;
  });
  const ticks = [0, 0.25, 0.5, 0.75, 1].map((f) => {
    const v = lo + f * (hi - lo);
    return { x: xOf(v), label: v.toPrecision(3) };
  });
  return { width, height: top + rowHeight * t.results.length + 22, domain: [lo, hi], left, right, ticks, strips };
}
