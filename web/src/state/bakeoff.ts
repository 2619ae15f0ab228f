// The compare view's bake-off (POST /api/compare): request building with the
// server's limits (GET /api/settings `compare`) checked first, a small job state machine for the progress
// indication, and the table's cells. Every figure is a simulation.

import type { BakeOff, BakeOffResult, CompareLimits, CompareRequest, JsonObject, RunConfig, Stats } from '../api/types';
import { fmtNum } from './diff';

export interface BakeoffOptions {
  /** Controller kinds; "current" means the editor's controller with its gains. */
  controllers: string[];
  runs: number;
  seed: number;
  plant: string;
  sensors: string;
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
  return {
    ok: true,
    request: { config, controllers, runs: o.runs, seed: o.seed, plant: o.plant, sensors: o.sensors },
    simulations: o.runs * controllers.length,
  };
}

export type JobState =
  | { phase: 'idle' }
  | { phase: 'running'; simulations: number; startedMs: number }
  | { phase: 'done'; table: BakeOff; elapsedMs: number }
  | { phase: 'error'; message: string; field?: string };

/** One bake-off at a time; a newer start makes an older answer stale (dropped). */
export class BakeoffJob {
  state: JobState = { phase: 'idle' };
  private generation = 0;
  onChange: ((s: JobState) => void) | null = null;

  async start(built: Built, send: (r: CompareRequest) => Promise<BakeOff>, now: () => number = () => performance.now()): Promise<void> {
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
