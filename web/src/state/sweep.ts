// Sweep page state and data shaping (no DOM): the job state driven by the
// server's events (docs/API.md, /api/sweeps/{id}/events, v1), progress text,
// the top view's screen mapping, colour ramp and hit test, and the config
// edit that loads a grid point's gains. Every value comes from the server:
// ρ_bound is a bound (3.2), ρ_sim a simulation (2.75).

import type { RunConfig } from '../api/types';
import type { components } from '../api/generated/openapi';

export type SweepStatus = components['schemas']['JobStatus'];

type Schemas = components['schemas'];

export type SweepProgress = Schemas['JobProgress'];
export type SweepGains = Schemas['PlotGains'];
export type SweepPoint = Schemas['PlotPoint'];
export type SweepPoints = Schemas['PointsAnswer'];
export type SweepJob = Schemas['SweepView'];
/** A message of /api/sweeps/{id}/events. */
export type SweepEvent = Schemas['SweepEvent'];

const STATUSES: readonly SweepStatus[] = ['queued', 'running', 'done', 'cancelled', 'failed'];

export function isFinal(s: SweepStatus): boolean {
  return s === 'done' || s === 'cancelled' || s === 'failed';
}

/** Parses one event message; `null` for anything that is not a v1 sweep event. */
export function parseEvent(text: string): SweepEvent | null {
  let v: unknown;
  try {
    v = JSON.parse(text);
  } catch {
    return null;
  }
  if (typeof v !== 'object' || v === null) return null;
  const o = v as Record<string, unknown>;
  if (o.v !== 1 || typeof o.id !== 'string' || typeof o.type !== 'string') return null;
  if (!['progress', 'done', 'cancelled', 'failed'].includes(o.type)) return null;
  if (!STATUSES.includes(o.status as SweepStatus)) return null;
  const p = o.progress as Record<string, unknown> | undefined;
  if (!p || typeof p.done !== 'number' || typeof p.total !== 'number') return null;
  return o as unknown as SweepEvent;
}

/** The job after an event (events of another job are ignored; `done` never goes down). */
export function applyEvent(job: SweepJob, ev: SweepEvent): SweepJob {
  if (ev.id !== job.id) return job;
  if (isFinal(job.status) && !isFinal(ev.status)) return job;
  const done = Math.max(job.progress.done, ev.progress.done);
  return {
    ...job,
    status: ev.status,
    progress: { ...ev.progress, done },
    summary: ev.summary ?? job.summary,
    error: ev.error ?? job.error,
  };
}

function fmtInt(n: number): string {
  return Math.round(n).toLocaleString('en-US');
}

/** Seconds as "42 s", "3 min 05 s", "1 h 02 min". */
export function fmtDuration(s: number): string {
  if (!Number.isFinite(s) || s < 0) return '—';
  if (s < 60) return `${Math.round(s)} s`;
  const m = Math.floor(s / 60);
  if (m < 60) return `${m} min ${String(Math.round(s - m * 60)).padStart(2, '0')} s`;
  const hh = Math.floor(m / 60);
  return `${hh} h ${String(m - hh * 60).padStart(2, '0')} min`;
}

/** "1,234 / 9,808 points (12.6 %) · 4,100 points/s · ETA 2 s". */
export function progressText(job: Pick<SweepJob, 'status' | 'progress'>): string {
  const p = job.progress;
  const pct = p.total > 0 ? ((100 * p.done) / p.total).toFixed(1) : '0.0';
  const parts = [`${fmtInt(p.done)} / ${fmtInt(p.total)} points (${pct} %)`];
  if (job.status === 'running' || job.status === 'queued') {
    parts.push(job.status === 'queued' ? 'queued' : `${fmtInt(p.rate_per_s)} points/s`);
    parts.push(`ETA ${p.eta_s == null ? '—' : fmtDuration(p.eta_s)}`);
  } else {
    parts.push(job.status);
  }
  if (p.resumed > 0) parts.push(`${fmtInt(p.resumed)} resumed`);
  return parts.join(' · ');
}

export type Metric = 'bound' | 'sim';

/** The plotted value of a point: ρ_bound (a bound) or ρ_sim (a simulation). */
export function metricValue(p: SweepPoint, m: Metric): number | null {
  const v = m === 'bound' ? p.rho_bound_rad : p.rho_sim_rad;
  return v != null && Number.isFinite(v) ? v : null;
}

/** The label of a metric; ρ_sim names the ρ window it integrates over when known (the flown configuration's `metrics.rho_window`). */
export function metricLabel(m: Metric, window?: string): string {
  if (m === 'bound') return 'ρ_bound (bound, (3.2)), rad per rad/s';
  return `ρ_sim (simulation, (2.75)${window ? ` over ${window}` : ''}), rad`;
}

export interface Extent {
  min: number;
  max: number;
}

/** min/max of finite values (a zero-width extent is widened so it maps). */
export function extent(values: (number | null)[]): Extent | null {
  let min = Infinity;
  let max = -Infinity;
  for (const v of values) {
    if (v === null || !Number.isFinite(v)) continue;
    if (v < min) min = v;
    if (v > max) max = v;
  }
  if (min > max) return null;
  if (min === max) {
    const d = Math.abs(min) * 0.05 || 1;
    return { min: min - d, max: max + d };
  }
  return { min, max };
}

/** 0..1 of v in e (clamped). */
export function unit(v: number, e: Extent): number {
  return Math.min(1, Math.max(0, (v - e.min) / (e.max - e.min)));
}

// Viridis, 9 stops (perceptually uniform, colour-blind safe).
const VIRIDIS: [number, number, number][] = [
  [68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
  [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37],
];

/** Colour of t ∈ [0, 1] (low = dark purple, high = yellow), as `rgb(r,g,b)`. */
export function ramp(t: number): string {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * (VIRIDIS.length - 1);
  const i = Math.min(VIRIDIS.length - 2, Math.floor(x));
  const f = x - i;
  const a = VIRIDIS[i]!;
  const b = VIRIDIS[i + 1]!;
  const c = a.map((av, k) => Math.round(av + (b[k]! - av) * f));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}

export interface ScreenPoint {
  x: number;
  y: number;
  color: string;
  point: SweepPoint;
}

export interface TopView {
  x: Extent;
  y: Extent;
  value: Extent | null;
  points: ScreenPoint[];
}

/** Maps points to a w×h plot area with `pad` pixels of margin: x = ρ3/ρ2, y = ρ1/ρ2 (up), colour = metric. */
export function topView(points: SweepPoint[], metric: Metric, w: number, h: number, pad = 40): TopView | null {
  const xs = extent(points.map((p) => p.rho3_over_rho2_per_s));
  const ys = extent(points.map((p) => p.rho1_over_rho2));
  if (!xs || !ys) return null;
  const value = extent(points.map((p) => metricValue(p, metric)));
  const out: ScreenPoint[] = [];
  for (const p of points) {
    const v = metricValue(p, metric);
    out.push({
      x: pad + unit(p.rho3_over_rho2_per_s, xs) * (w - 2 * pad),
      y: h - pad - unit(p.rho1_over_rho2, ys) * (h - 2 * pad),
      color: v === null || !value ? 'rgb(150,150,150)' : ramp(unit(v, value)),
      point: p,
    });
  }
  return { x: xs, y: ys, value, points: out };
}

/** The point nearest to (x, y) within `radius` pixels, or null. */
export function nearest(pts: ScreenPoint[], x: number, y: number, radius = 8): ScreenPoint | null {
  let best: ScreenPoint | null = null;
  let bd = radius * radius;
  for (const p of pts) {
    const d = (p.x - x) ** 2 + (p.y - y) ** 2;
    if (d <= bd) {
      bd = d;
      best = p;
    }
  }
  return best;
}

/**
 * Puts a grid point's gains into a configuration: the linear controller (2.12)
 * with K_P, K_I, λ, and ω_max on every maneuver segment. γ is a parameter of
 * the certificate (K = (γJ)⁻¹), not of the controller, so it is not part of
 * the configuration. Returns false (and changes nothing) without K_P.
 */
export function applyGains(c: RunConfig, g: SweepGains): boolean {
  if (!g.k_p) return false;
  c.controller = { kind: 'linear', k_p: [...g.k_p], k_i: [...g.k_i], lambda_per_s: g.lambda_per_s };
  const w = g.omega_max_rad_s;
  const segs = c.maneuver?.segments;
  if (w != null && Array.isArray(segs)) for (const s of segs) s.omega_max_rad_s = w;
  return true;
}

/** One line describing a point, every number labelled bound or simulation. */
export function describePoint(p: SweepPoint): string {
  const g = p.gains;
  const e = (x: number) => x.toExponential(3);
  const kp = g.k_p ? g.k_p.map(e).join(', ') : '—';
  const parts = [
    `grid point ${p.index}`,
    `K_P = [${kp}] N·m·s/rad`,
    `K_I = [${g.k_i.map(e).join(', ')}] kg·m²`,
    `λ = ${g.lambda_per_s} 1/s`,
    `γ = ${g.gamma_per_s} 1/s (certificate)`,
    `ω_max = ${g.omega_max_rad_s ?? '—'} rad/s`,
    `ρ_bound = ${p.rho_bound_rad == null ? '—' : p.rho_bound_rad.toPrecision(4)} rad (bound)`,
    `ρ_sim = ${p.rho_sim_rad == null ? '— (not simulated)' : `${p.rho_sim_rad.toPrecision(4)} rad (simulation)`}`,
  ];
  if (p.crashed) parts.push('crashed in simulation');
  return parts.join(' · ');
}

/** The shard choices of the page: label and `i/n`. */
export const SHARDS: { value: string; label: string }[] = [
  { value: '1/2000', label: '1/2000 of the grid (seconds)' },
  { value: '1/100', label: '1/100 of the grid' },
  { value: '1/20', label: '1/20 of the grid' },
  { value: '1/1', label: 'the whole grid' },
];

/** Points of shard `i/n` of a grid of `total` points (interleaved, as the server). */
export function shardSize(total: number, shard: string): number {
  const m = /^(\d+)\/(\d+)$/.exec(shard);
  if (!m) return 0;
  const i = Number(m[1]);
  const n = Number(m[2]);
  if (!(n >= 1 && i >= 1 && i <= n)) return 0;
  return Math.floor(total / n) + (total % n > i - 1 ? 1 : 0);
}

export type SweepSummary = Schemas['SweepSummary'];
export type Chapter3 = Schemas['Chapter3'];

/** The Chapter 3 part of a finished job's summary, as lines of text built
 *  from the server's fields only (messages, values, units and sources are
 *  the server's; the web adds no figure of its own). */
export interface Chapter3Lines {
  /** The best point and the grid edge it sits on (the server's message), or that it is interior. */
  best: string;
  /** The grid-edge message, when the best point is on an edge. */
  edge: string | null;
  /** What --extend-until-interior did, one line per grid swept. */
  extension: string[];
  /** The maneuver check against the grid's [plant]. */
  plant: string;
  /** Spearman's ρ between ρ_bound (a bound) and ρ_sim (a simulation), per plant. */
  correlations: string[];
  /** The constants the seed does not give: [field, symbol, value unit, source]. */
  assumptions: [string, string, string, string][];
}

export function chapter3Lines(s: SweepSummary): Chapter3Lines {
  const c: Chapter3 = s.chapter3 ?? { assumptions: [] };
  const b = s.best;
  const best = b
    ? `Best point (smallest f0 = ${b.row.f0?.toPrecision(4) ?? '—'}, a bound): grid point ${b.row.index}, ${b.on_edge.length ? `on the grid's edge (${b.on_edge.join(', ')})` : 'inside the grid'}. ${s.counts.optimal} optimal, ${s.counts.screened} screened, ${s.counts.infeasible} infeasible.`
    : 'No feasible point in this part of the grid.';
  const x = c.extension;
  const extension = x
    ? [
        `Extended until interior (at most ${x.max_extensions} extensions, ${x.max_points.toLocaleString('en-US')} points): ${x.stopped}.`,
        ...x.steps.map(
          (st) =>
            `Step ${st.step}: ${st.points.toLocaleString('en-US')} points (${st.computed.toLocaleString('en-US')} solved), ${st.axes.length ? st.axes.join('; ') : 'the grid as given'}; best ${st.best_index ?? '—'}, f0 = ${st.best_f0?.toPrecision(4) ?? '—'}${st.on_edge.length ? `, on ${st.on_edge.join(', ')}` : ', interior'}.`,
        ),
      ]
    : [];
  const p = c.plant_check;
  const plant = p ? `${p.forced && p.mismatches.length ? 'FORCED: ' : ''}${p.message}.` : 'Maneuver not checked against the grid (no maneuver flown).';
  const correlations = (c.rank_correlations ?? []).map(
    (r) =>
      `Spearman ρ between ρ_bound (bound) and ${r.column} (simulation${r.plant ? `, ${r.plant} plant` : ''}) over ${r.n.toLocaleString('en-US')} optimal points (${r.crashed} crashed): ${r.spearman == null ? 'undefined' : r.spearman.toFixed(3)}.`,
  );
  const assumptions = c.assumptions.map((a): [string, string, string, string] => [a.field, a.symbol, `${a.value}${a.unit ? ` ${a.unit}` : ''}`, a.source]);
  return { best, edge: c.edge?.message ?? null, extension, plant, correlations, assumptions };
}
