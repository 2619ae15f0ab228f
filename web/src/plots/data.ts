// Plot data shaping: runs come as named columns (docs/API.md CompactRun);
// charts take uPlot's AlignedData ([x, y1, y2, ...]). No physics here.

import type { CompactRun, FullRun, PhaseName, PhaseSpan } from '../api/types';

/** One table: a shared x column and y columns of the same length. */
export interface Table {
  x: ArrayLike<number>;
  ys: ArrayLike<number>[];
}

/** uPlot's AlignedData with gaps as null. */
export type Aligned = [number[], ...(number | null)[][]];

/** The column `name`, or an array of zeros (older servers may lack one). */
export function column(run: CompactRun, name: string): ArrayLike<number> {
  const c = run.columns[name];
  if (c) return c;
  const n = run.columns.t_s?.length ?? 0;
  return new Array<number>(n).fill(0);
}

const AXES = ['b1', 'b2', 'b3'] as const;
const N_AXES = ['n1', 'n2', 'n3'] as const;

/** POST /api/simulate's nested `Run` as the live socket's named columns. */
export function fromFullRun(run: FullRun): CompactRun {
  const t = run.telemetry;
  const columns: Record<string, number[]> = { t_s: t.t_s };
  N_AXES.forEach((a, i) => {
    columns[`pos_${a}_m`] = t.pos_world_m[i] ?? [];
    columns[`vel_${a}_m_s`] = t.vel_world_m_s[i] ?? [];
  });
  t.q_world_from_body.forEach((c, i) => (columns[`q${i}`] = c));
  AXES.forEach((a, i) => {
    columns[`omega_${a}_rad_s`] = t.omega_body_rad_s[i] ?? [];
    columns[`gyro_${a}_rad_s`] = t.gyro_body_rad_s[i] ?? [];
    columns[`omega_d_${a}_rad_s`] = t.omega_d_body_rad_s[i] ?? [];
    columns[`tau_cmd_${a}_nm`] = t.torque_cmd_body_nm[i] ?? [];
    columns[`tau_applied_${a}_nm`] = t.torque_applied_body_nm[i] ?? [];
  });
  columns.e_omega_norm_rad_s = t.e_omega_norm_rad_s;
  columns.flip_angle_rad = t.flip_angle_rad;
  columns.attitude_error_rad = t.attitude_error_rad;
  columns.thrust_cmd_n = t.thrust_cmd_n;
  columns.thrust_applied_n = t.thrust_applied_n;
  t.rotor_thrust_n.forEach((c, i) => (columns[`rotor${i + 1}_thrust_n`] = c));
  t.rotor_saturated.forEach((c, i) => (columns[`rotor${i + 1}_saturated`] = c));
  columns.phase = t.phase;
  return {
    kind: run.kind,
    exit: run.exit,
    crash: run.crash ?? null,
    metrics: run.metrics,
    phases: run.phases,
    warnings: run.warnings,
    ...(run.truth?.length ? { truth: run.truth } : {}),
    telemetry_rate_hz: run.telemetry_rate_hz,
    samples_full: t.t_s.length,
    samples: t.t_s.length,
    columns,
    ...(run.internals ? { internals: run.internals } : {}),
    ...(run.excitation ? { excitation: run.excitation } : {}),
  };
}

/**
 * Min/max decimation to at most `maxPoints` samples (pairs per bucket, in
 * time order), keeping the first and last sample. Returns indices into x.
 */
export function minMaxIndices(ys: ArrayLike<number>[], n: number, maxPoints: number): number[] {
  if (n <= maxPoints || maxPoints < 4) return Array.from({ length: n }, (_, i) => i);
  const buckets = Math.floor((maxPoints - 2) / 2);
  const keep = new Set<number>([0, n - 1]);
  const y = ys[0];
  for (let b = 0; b < buckets; b++) {
    const lo = 1 + Math.floor((b * (n - 2)) / buckets);
    const hi = 1 + Math.floor(((b + 1) * (n - 2)) / buckets);
    if (hi <= lo) continue;
    let iMin = lo;
    let iMax = lo;
    if (y) {
      for (let i = lo; i < hi; i++) {
        const v = y[i] ?? 0;
        if (v < (y[iMin] ?? 0)) iMin = i;
        if (v > (y[iMax] ?? 0)) iMax = i;
      }
    }
    keep.add(iMin);
    keep.add(iMax);
  }
  return [...keep].sort((a, b) => a - b);
}

/** Picks `idx` from a column. */
export function pick(c: ArrayLike<number>, idx: number[]): number[] {
  return idx.map((i) => c[i] ?? 0);
}

/**
 * Joins tables on their x values (sorted union); each table's columns get
 * null where it has no sample. Output columns: x, then every table's ys in order.
 */
export function mergeTables(tables: Table[]): Aligned {
  if (tables.length === 1) {
    const t = tables[0]!;
    return [Array.from(t.x), ...t.ys.map((y) => Array.from(y))] as Aligned;
  }
  const xs: number[] = [];
  for (const t of tables) for (let i = 0; i < t.x.length; i++) xs.push(t.x[i]!);
  xs.sort((a, b) => a - b);
  const x: number[] = [];
  for (const v of xs) if (x.length === 0 || v !== x[x.length - 1]) x.push(v);
  const out: Aligned = [x];
  for (const t of tables) {
    const cols = t.ys.map(() => new Array<number | null>(x.length).fill(null));
    let j = 0;
    for (let i = 0; i < t.x.length; i++) {
      const xv = t.x[i]!;
      while (j < x.length && x[j]! < xv) j++;
      if (j < x.length && x[j] === xv) cols.forEach((c, k) => (c[j] = t.ys[k]![i] ?? null));
    }
    out.push(...cols);
  }
  return out;
}

/**
 * Puts overlay tables (ghost, pins) on the first table's x grid by linear
 * interpolation, so a plot draws one x column of about the current run's
 * length instead of the union of every run's samples. x values of overlays
 * beyond the first table's end are appended (the first table is null there);
 * an overlay is null outside its own time span.
 */
export function alignTables(tables: Table[]): Aligned {
  const [first, ...rest] = tables;
  if (!first) return [[]];
  if (rest.length === 0) return mergeTables([first]);
  const x0 = Array.from(first.x);
  const last = x0.length ? x0[x0.length - 1]! : -Infinity;
  const tail: number[] = [];
  for (const t of rest) for (let i = 0; i < t.x.length; i++) if (t.x[i]! > last) tail.push(t.x[i]!);
  tail.sort((a, b) => a - b);
  const x = x0.slice();
  for (const v of tail) if (v !== x[x.length - 1]) x.push(v);
  const n = x.length;
  const out: Aligned = [x];
  for (const y of first.ys) {
    const c = new Array<number | null>(n).fill(null);
    for (let i = 0; i < x0.length; i++) c[i] = y[i] ?? null;
    out.push(c);
  }
  for (const t of rest) {
    const tx = t.x;
    const m = tx.length;
    const cols = t.ys.map(() => new Array<number | null>(n).fill(null));
    if (m > 0) {
      const lo = tx[0]!;
      const hi = tx[m - 1]!;
      let j = 0;
      for (let i = 0; i < n; i++) {
        const xv = x[i]!;
        if (xv < lo || xv > hi) continue;
        while (j < m - 2 && tx[j + 1]! < xv) j++;
        const a = tx[j]!;
        const b = tx[j + 1] ?? a;
        const f = b > a ? Math.min(1, Math.max(0, (xv - a) / (b - a))) : 0;
        t.ys.forEach((y, k) => {
          const ya = y[j] ?? 0;
          const yb = y[j + 1] ?? ya;
          cols[k]![i] = ya + (yb - ya) * f;
        });
      }
    }
    out.push(...cols);
  }
  return out;
}

export interface Band {
  /** A phase name (the quadrotor's `PhaseName`, or a flapping-wing run's phase). */
  phase: string;
  label: string;
  start: number;
  end: number;
}

export const PHASE_LABEL: Record<PhaseName, string> = {
  hover: 'hover',
  climb: 'climb',
  maneuver: 'maneuver',
  dr1: 'DR-1',
  dr2: 'DR-2',
};

/** Phase spans to shade; hover is left unshaded. */
export function phaseBands(phases: PhaseSpan[]): Band[] {
  return phases
    .filter((p) => p.phase !== 'hover' && p.end_s > p.start_s)
    .map((p) => ({ phase: p.phase, label: PHASE_LABEL[p.phase] ?? p.phase, start: p.start_s, end: p.end_s }));
}

/** [start, end] time spans where `flag` is non-zero. */
export function flagSpans(t: ArrayLike<number>, flag: ArrayLike<number>): [number, number][] {
  const out: [number, number][] = [];
  let start: number | null = null;
  for (let i = 0; i < t.length; i++) {
    const on = (flag[i] ?? 0) !== 0;
    if (on && start === null) start = t[i]!;
    if (!on && start !== null) {
      out.push([start, t[i]!]);
      start = null;
    }
  }
  if (start !== null && t.length > 0) out.push([start, t[t.length - 1]!]);
  return out;
}

/** Index of the last sample with t ≤ time (binary search; 0 before the start). */
export function indexAt(t: ArrayLike<number>, time: number): number {
  let lo = 0;
  let hi = t.length - 1;
  if (hi < 0) return 0;
  if (time <= t[0]!) return 0;
  if (time >= t[hi]!) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (t[mid]! <= time) lo = mid;
    else hi = mid;
  }
  return lo;
}

/** Linear interpolation of column `c` at `time`. */
export function valueAt(t: ArrayLike<number>, c: ArrayLike<number>, time: number): number {
  const i = indexAt(t, time);
  const t0 = t[i] ?? 0;
  const t1 = t[i + 1];
  if (t1 === undefined || t1 === t0) return c[i] ?? 0;
  const a = Math.min(1, Math.max(0, (time - t0) / (t1 - t0)));
  return (c[i] ?? 0) * (1 - a) + (c[i + 1] ?? 0) * a;
}

/** Evenly spaced times in [t0, t1], n ≥ 2 of them. */
export function evenTimes(t0: number, t1: number, n: number): number[] {
  if (n <= 1) return [t0];
  return Array.from({ length: n }, (_, i) => t0 + ((t1 - t0) * i) / (n - 1));
}
