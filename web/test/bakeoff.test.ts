import { describe, expect, it } from 'vitest';
import { BakeoffJob, bakeoffRows, buildRequest as build, distributionPlot, isMonteCarlo, monteCarloRows, statCell, type JobState } from '../src/state/bakeoff';
import { flipAxis, internalPlots, internalTable } from '../src/plots/internals';
import type { BakeOff, CompareAnswer, CompareLimits, MonteCarlo, RunConfig, RunInternals } from '../src/api/types';

/** As GET /api/settings `compare` answers (server/app/src/server/routes/compare.rs). */
const limits: CompareLimits = {
  max_runs: 20,
  max_controllers: 6,
  max_simulated_s: 1200,
  plants: ['ideal', 'lti', 'ltv4', 'ltv5', 'rotor'],
  sensors: ['ideal', 'real'],
  max_randomize: 200,
  max_flights: 6000,
  uncertainty_sets: ['crazyflie-typical'],
};
const MAX_RUNS = limits.max_runs;
const buildRequest = (c: RunConfig, o: Parameters<typeof build>[1]) => build(c, o, limits);

const config: RunConfig = {
  schema_version: 2,
  vehicle: 'crazyflie2',
  maneuver: { name: 'flip', segments: [] },
  controller: { kind: 'adaptive', p0: 1e7 },
};
const opts = { controllers: ['linear', 'current'], runs: 2, seed: 1, plant: 'rotor', sensors: 'real' };

describe('bake-off request', () => {
  it('builds the request with the editor controller as given', () => {
    const b = buildRequest(config, opts);
    expect(b.ok).toBe(true);
    if (!b.ok) return;
    expect(b.simulations).toBe(4);
    expect(b.request.controllers).toEqual(['linear', { kind: 'adaptive', p0: 1e7 }]);
    expect(b.request).toMatchObject({ runs: 2, seed: 1, plant: 'rotor', sensors: 'real' });
  });
  it('names the field at fault with the allowed range', () => {
    const bad = (o: Partial<typeof opts>) => buildRequest(config, { ...opts, ...o });
    expect(bad({ runs: 0 })).toMatchObject({ ok: false, field: 'runs' });
    const over = bad({ runs: MAX_RUNS + 1 });
    expect(over).toMatchObject({ ok: false, field: 'runs' });
    expect(!over.ok && over.message).toContain('1 to 20');
    expect(bad({ runs: 1.5 })).toMatchObject({ ok: false, field: 'runs' });
    expect(bad({ controllers: [] })).toMatchObject({ ok: false, field: 'controllers' });
    expect(bad({ controllers: Array<string>(7).fill('linear') })).toMatchObject({ ok: false, field: 'controllers' });
    expect(bad({ seed: -1 })).toMatchObject({ ok: false, field: 'seed' });
    expect(bad({ plant: 'quantum' })).toMatchObject({ ok: false, field: 'plant' });
    expect(bad({ sensors: 'perfect' })).toMatchObject({ ok: false, field: 'sensors' });
  });
});

const stats = (m: number) => ({ mean: m, std: 0.01, min: m - 0.02, max: m + 0.02 });
const table: BakeOff = {
  kind: 'simulation',
  maneuver: 'cobra',
  plant: 'rotor',
  rho_window: 'maneuver',
  seeds: [1, 2],
  results: [
    { controller: 'linear', gains: 'default', gains_source: 'tuned by the docs/adaptive.md §8 method', runs: 2, rho_rad: stats(0.2), rho_rms: stats(0.3), theta_max_deg: stats(2), altitude_lost_m: stats(2), crashes: 0, rho_change_pct: 0 },
    { controller: 'modular', gains: 'custom', gains_source: 'user-supplied gains (not a catalogue set)', runs: 2, rho_rad: stats(0.1), rho_rms: stats(0.2), theta_max_deg: stats(1), altitude_lost_m: stats(2), crashes: 1, rho_change_pct: -50 },
  ],
};

describe('bake-off job and table', () => {
  it('goes running → done and drops a stale answer', async () => {
    const job = new BakeoffJob();
    const seen: JobState['phase'][] = [];
    job.onChange = (s) => seen.push(s.phase);
    let t = 0;
    const built = buildRequest(config, opts);
    let release: (b: BakeOff) => void = () => {};
    const slow = new Promise<CompareAnswer>((r) => (release = r));
    const first = job.start(built, () => slow, () => (t += 100));
    await job.start(built, () => Promise.resolve(table), () => (t += 100));
    expect(job.state.phase).toBe('done');
    release({ ...table, maneuver: 'stale' });
    await first;
    expect(job.state.phase === 'done' && job.state.table.maneuver).toBe('cobra');
    expect(seen).toEqual(['running', 'running', 'done']);
  });
  it('reports the server error with its field', async () => {
    const job = new BakeoffJob();
    await job.start(buildRequest(config, opts), () => Promise.reject(Object.assign(new Error('x'), { body: { message: 'runs: 99 is not allowed', field: 'runs' } })));
    expect(job.state).toEqual({ phase: 'error', message: 'runs: 99 is not allowed', field: 'runs' });
    await job.start(buildRequest(config, { ...opts, runs: 0 }), () => Promise.resolve(table));
    expect(job.state).toMatchObject({ phase: 'error', field: 'runs' });
  });
  it('formats the rows and marks the best', () => {
    const rows = bakeoffRows(table);
    expect(rows.map((r) => r.best)).toEqual([false, true]);
    expect(rows[0]!.change).toBe('reference');
    expect(rows[1]!.change).toBe('-50 %');
    expect(rows[1]!.crashes).toBe('1/2');
    // Each row carries the server's gain set and its source, as given.
    expect(rows.map((r) => r.gains)).toEqual(['default', 'custom']);
    expect(rows[0]!.gainsSource).toBe('tuned by the docs/adaptive.md §8 method');
    expect(statCell(stats(0.1), 3)).toBe('0.100 ± 0.010 [0.080, 0.120]');
  });
});

describe('internals plots', () => {
  const ch4 = ['tau_f_b1_nm', 'tau_f_hat_b1_nm', 'eps_b1', 'a_hat_b1_per_s', 'a_hat_b2_per_s', 'b_hat_b1_per_s', ...[1, 2, 3, 4, 5, 6].map((q) => `theta${q}_b1`)];
  it('offers the seed figures for the Chapter-4 names', () => {
    const p = internalPlots(ch4, 'b1');
    expect(p.map((x) => x.id)).toEqual(['int_torque', 'int_a_hat', 'int_b_hat', 'int_theta_const', 'int_theta_var', 'int_eps']);
    expect(p[0]!.series.map((s) => s.name)).toEqual(['tau_f_b1_nm', 'tau_f_hat_b1_nm']);
    expect(p[1]!.series.map((s) => s.name)).toEqual(['a_hat_b1_per_s', 'a_hat_b2_per_s']);
  });
  it('falls back to the observer torque and z, and offers nothing for the linear controller', () => {
    const p = internalPlots(['tau_b2_nm', 'z_b2_nm', 'a_hat_b2_per_s'], 'b2');
    expect(p.map((x) => x.id)).toEqual(['int_torque', 'int_a_hat', 'int_eps']);
    expect(internalPlots(['v_b1_nm', 'v_b2_nm', 'v_b3_nm'], 'b1')).toEqual([]);
  });
  it('picks the flip axis and shapes the table', () => {
    expect(flipAxis({ omega_d_b1_rad_s: [0, 1], omega_d_b2_rad_s: [0, -30], omega_d_b3_rad_s: [2] })).toBe('b2');
    const int: RunInternals = { controller: 'adaptive', names: ['eps_b1'], t_s: [0.5, 0.502], values: [[1, 2]] };
    const plot = internalPlots(int.names, 'b1')[0]!;
    expect(internalTable(int, plot)).toEqual({ x: [0.5, 0.502], ys: [[1, 2]] });
    expect(internalTable(int, { ...plot, series: [{ name: 'missing', label: '', color: 'b1' }] }).ys).toEqual([[0, 0]]);
  });
});

describe('live messages when the controller kind changes', () => {
  it('sends the whole configuration, since the server holds defaults the client never saw', async () => {
    const { nextMessage } = await import('../src/api/live');
    const base: RunConfig = { ...config, controller: undefined };
    delete base.controller;
    const next: RunConfig = { ...config, controller: { kind: 'adaptive', p0: 1e7 } };
    expect(nextMessage(1, base, next, 2000).kind).toBe('config');
    const linear: RunConfig = { ...config, controller: { kind: 'linear', lambda_per_s: 100 } };
    expect(nextMessage(2, linear, next, 2000).kind).toBe('config');
    // A gain change within one kind stays a patch.
    const next2: RunConfig = { ...config, controller: { kind: 'adaptive', p0: 1e6 } };
    const m = nextMessage(3, next, next2, 2000);
    expect(m.kind).toBe('patch');
    expect(m.msg?.type === 'patch' ? m.msg.patch : null).toEqual({ controller: { p0: 1e6 } });
  });
});

describe('Monte Carlo bake-off', () => {
  it('asks for N truth vehicles from a shipped set, checked against the limits first', () => {
    const b = buildRequest(config, { ...opts, randomize: 50 });
    expect(b.ok).toBe(true);
    if (!b.ok) return;
    expect(b.request).toMatchObject({ randomize: 50, uncertainty: 'crazyflie-typical', seed: 1 });
    expect(b.simulations).toBe(100);
    const plain = buildRequest(config, { ...opts, randomize: 0 });
    expect(plain.ok && 'randomize' in plain.request).toBe(false);
    const over = buildRequest(config, { ...opts, randomize: 201 });
    expect(over).toMatchObject({ ok: false, field: 'randomize' });
    expect(!over.ok && over.message).toContain('1 to 200');
    expect(buildRequest(config, { ...opts, randomize: 2.5 })).toMatchObject({ ok: false, field: 'randomize' });
    expect(build(config, { ...opts, randomize: 200 }, { ...limits, max_flights: 300 })).toMatchObject({ ok: false, field: 'randomize' });
    expect(buildRequest(config, { ...opts, randomize: 3, uncertainty: 'mars' })).toMatchObject({ ok: false, field: 'uncertainty' });
  });

  const q = (p50: number) => ({ mean: p50 + 0.001, p5: p50 - 0.01, p50, p95: p50 + 0.02 });
  const mc: MonteCarlo = {
    kind: 'simulation',
    maneuver: 'flip',
    plant: 'rotor',
    rho_window: 'maneuver',
    uncertainty: 'Crazyflie 2.x, typical',
    seed: 1,
    draws: 3,
    truths: [],
    results: [
      { controller: 'linear', gains: 'seed-style', gains_source: 'hand-picked', flights: 3, crashes: 1, crash_rate: 1 / 3, rho_rad: q(0.2), rho_samples_rad: [0.19, null, 0.22] },
      { controller: 'lyapunov', gains: 'default', gains_source: 'tuned', flights: 3, crashes: 0, crash_rate: 0, rho_rad: q(0.1), rho_samples_rad: [0.09, 0.1, 0.12] },
      { controller: 'geometric', gains: 'formula', gains_source: 'formula', flights: 3, crashes: 3, crash_rate: 1, rho_rad: null, rho_samples_rad: [null, null, null] },
    ],
  };

  it('tells the answers apart and formats the rows', () => {
    expect(isMonteCarlo(mc)).toBe(true);
    expect(isMonteCarlo(table)).toBe(false);
    const rows = monteCarloRows(mc);
    expect(rows.map((r) => r.best)).toEqual([false, true, false]);
    expect(rows[0]).toMatchObject({ gains: 'seed-style', gainsSource: 'hand-picked', p50: '0.2000', p5: '0.1900', p95: '0.2200', crashes: '1/3 (33 %)' });
    expect(rows[2]).toMatchObject({ mean: '–', p50: '–', crashes: '3/3 (100 %)' });
  });

  it('places every flight on one shared ρ axis', () => {
    const g = distributionPlot(mc, 640);
    expect(g.domain).toEqual([0.09, 0.22]);
    expect(g.strips.map((s) => s.dots.length)).toEqual([2, 3, 0]);
    const x = (v: number) => g.left + ((v - 0.09) / (0.22 - 0.09)) * (640 - g.left - g.right);
    expect(g.strips[1]!.dots[0]!.x).toBeCloseTo(g.left, 9);
    expect(g.strips[0]!.dots[1]!.x).toBeCloseTo(640 - g.right, 9);
    expect(g.strips[0]!.p50).toBeCloseTo(x(0.2), 9);
    expect(g.strips[2]!.p50).toBeUndefined();
    expect(g.strips[0]!.y).toBeLessThan(g.strips[1]!.y);
    expect(g.ticks[0]!.label).toBe('0.0900');
  });
});
