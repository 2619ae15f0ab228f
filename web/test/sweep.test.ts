import { describe, expect, it } from 'vitest';
import {
  applyEvent,
  applyGains,
  chapter3Lines,
  describePoint,
  extent,
  fmtDuration,
  nearest,
  parseEvent,
  progressText,
  ramp,
  shardSize,
  topView,
  type SweepJob,
  type SweepPoint,
} from '../src/state/sweep';
import type { RunConfig } from '../src/api/types';

/** A job's summary (only passed through by applyEvent). */
const SUMMARY = { rows: 491 } as unknown as NonNullable<SweepJob['summary']>;

function job(over: Partial<SweepJob> = {}): SweepJob {
  return {
    id: 'abc',
    status: 'running',
    grid: 'table-3-1',
    shard: '1/2000',
    simulate: true,
    points: 491,
    progress: { done: 10, total: 491, resumed: 0, rate_per_s: 2000, eta_s: 0.24 },
    summary: null,
    error: null,
    created_at: '2026-12-18T17:00:00Z',
    ...over,
  };
}

function pt(index: number, r31: number, r12: number, bound: number | null, sim: number | null): SweepPoint {
  return {
    index,
    rho3_over_rho2_per_s: r31,
    rho1_over_rho2: r12,
    rho_bound_rad: bound,
    rho_sim_rad: sim,
    crashed: sim === null ? null : false,
    f0: 0.7,
    gains: { k_p: [1e-3, 2e-3, 3e-3], k_i: [8e-6, 9e-6, 1e-5], lambda_per_s: 300, gamma_per_s: 220, omega_max_rad_s: 30 },
  };
}

describe('sweep events', () => {
  it('parses v1 events and refuses anything else', () => {
    const ok = parseEvent('{"v":1,"type":"progress","id":"abc","status":"running","progress":{"done":5,"total":9,"resumed":0,"rate_per_s":1,"eta_s":null}}');
    expect(ok?.progress.done).toBe(5);
    expect(parseEvent('{"v":2,"type":"progress","id":"abc","status":"running","progress":{"done":5,"total":9}}')).toBeNull();
    expect(parseEvent('{"v":1,"type":"result","id":"abc","status":"running","progress":{"done":5,"total":9}}')).toBeNull();
    expect(parseEvent('{"v":1,"type":"done","id":"abc","status":"finished","progress":{"done":5,"total":9}}')).toBeNull();
    expect(parseEvent('{"v":1,"type":"done","id":"abc","status":"done"}')).toBeNull();
    expect(parseEvent('not json')).toBeNull();
    expect(parseEvent('null')).toBeNull();
  });
  it('applies events of its own job; done never goes down; a final state sticks', () => {
    const j = job();
    const ev = parseEvent('{"v":1,"type":"progress","id":"abc","status":"running","progress":{"done":200,"total":491,"resumed":0,"rate_per_s":900,"eta_s":0.3}}')!;
    const j2 = applyEvent(j, ev);
    expect(j2.progress.done).toBe(200);
    expect(j2.progress.rate_per_s).toBe(900);
    expect(applyEvent(j2, { ...ev, progress: { ...ev.progress, done: 150 } }).progress.done).toBe(200);
    expect(applyEvent(j2, { ...ev, id: 'other', progress: { ...ev.progress, done: 400 } })).toBe(j2);
    const done = applyEvent(j2, { ...ev, type: 'done', status: 'done', progress: { ...ev.progress, done: 491 }, summary: SUMMARY });
    expect(done.status).toBe('done');
    expect(done.summary).toEqual(SUMMARY);
    expect(applyEvent(done, ev).status).toBe('done');
  });
  it('writes progress with rate and ETA, or the final status', () => {
    expect(progressText(job())).toBe('10 / 491 points (2.0 %) · 2,000 points/s · ETA 0 s');
    expect(progressText(job({ progress: { done: 1234, total: 980837, resumed: 5, rate_per_s: 4100.4, eta_s: 238.9 } }))).toBe(
      '1,234 / 980,837 points (0.1 %) · 4,100 points/s · ETA 3 min 59 s · 5 resumed',
    );
    expect(progressText(job({ status: 'queued', progress: { done: 0, total: 10, resumed: 0, rate_per_s: 0, eta_s: null } }))).toBe('0 / 10 points (0.0 %) · queued · ETA —');
    expect(progressText(job({ status: 'done', progress: { done: 491, total: 491, resumed: 0, rate_per_s: 1, eta_s: 0 } }))).toBe('491 / 491 points (100.0 %) · done');
    expect(fmtDuration(3725)).toBe('1 h 02 min');
    expect(fmtDuration(Number.NaN)).toBe('—');
  });
});

describe('sweep plots', () => {
  it('maps the top view: x = ρ3/ρ2, y = ρ1/ρ2 upwards, colour by the chosen ρ', () => {
    const pts = [pt(1, 10, 0.2, 0.1, 0.5), pt(2, 30, 0.8, 0.3, null), pt(3, 20, 0.5, 0.2, 1.5)];
    const v = topView(pts, 'bound', 200, 100, 10)!;
    expect(v.points[0]).toMatchObject({ x: 10, y: 90 });
    expect(v.points[1]).toMatchObject({ x: 190, y: 10 });
    expect(v.points[2]!.x).toBeCloseTo(100);
    expect(v.points[0]!.color).toBe(ramp(0));
    expect(v.points[1]!.color).toBe(ramp(1));
    const s = topView(pts, 'sim', 200, 100, 10)!;
    expect(s.value).toEqual({ min: 0.5, max: 1.5 });
    expect(s.points[1]!.color).toBe('rgb(150,150,150)'); // not simulated
    expect(topView([], 'bound', 200, 100)).toBeNull();
  });
  it('finds the clicked point, or none', () => {
    const v = topView([pt(1, 10, 0.2, 0.1, 0.5), pt(2, 30, 0.8, 0.3, null)], 'bound', 200, 100, 10)!;
    expect(nearest(v.points, 12, 88)?.point.index).toBe(1);
    expect(nearest(v.points, 188, 14)?.point.index).toBe(2);
    expect(nearest(v.points, 100, 50)).toBeNull();
  });
  it('ramps from purple to yellow and widens flat extents', () => {
    expect(ramp(0)).toBe('rgb(68,1,84)');
    expect(ramp(1)).toBe('rgb(253,231,37)');
    expect(ramp(2)).toBe(ramp(1));
    expect(extent([null, 2, 2])).toEqual({ min: 1.9, max: 2.1 });
    expect(extent([null])).toBeNull();
  });
  it('counts shard sizes as the server does', () => {
    expect(shardSize(980837, '1/2000')).toBe(491);
    expect(shardSize(980837, '2000/2000')).toBe(490);
    expect(shardSize(980837, '1/1')).toBe(980837);
    expect(shardSize(10, '0/3')).toBe(0);
  });
});

describe('loading a grid point', () => {
  it('puts K_P, K_I, λ into the linear controller and ω_max on every segment', () => {
    const c = {
      maneuver: { name: 'x', segments: [{ axis: [1, 0, 0], theta_g_rad: [1, 2, 1], omega_max_rad_s: 20 }, { axis: [0, 1, 0], theta_g_rad: [1, 2, 1], omega_max_rad_s: 25 }] },
      controller: { kind: 'backstepping', k1: [1, 1, 1] },
    } as unknown as RunConfig;
    const p = pt(128, 80, 0.64, 0.031, 0.22);
    expect(applyGains(c, p.gains)).toBe(true);
    expect(c.controller).toEqual({ kind: 'linear', k_p: [1e-3, 2e-3, 3e-3], k_i: [8e-6, 9e-6, 1e-5], lambda_per_s: 300 });
    expect(c.maneuver.segments.map((s) => s.omega_max_rad_s)).toEqual([30, 30]);
    // the point's arrays are copies, not shared
    (c.controller!.k_p as number[])[0] = 9;
    expect(p.gains.k_p![0]).toBe(1e-3);
    const none = { ...p.gains, k_p: null };
    const c2 = { maneuver: { name: 'y', segments: [] } } as unknown as RunConfig;
    expect(applyGains(c2, none)).toBe(false);
    expect(c2.controller).toBeUndefined();
  });
  it('labels bound and simulation', () => {
    const d = describePoint(pt(128, 80, 0.64, 0.031, 0.22));
    expect(d).toContain('ρ_bound = 0.03100 rad (bound)');
    expect(d).toContain('ρ_sim = 0.2200 rad (simulation)');
    expect(d).toContain('γ = 220 1/s (certificate)');
    expect(describePoint(pt(1, 1, 1, 0.1, null))).toContain('not simulated');
  });
});

describe('chapter3Lines', () => {
  const summary = {
    total: 8,
    rows: 8,
    resumed: 0,
    computed: 8,
    complete: true,
    counts: { optimal: 6, screened: 2, infeasible: 0, not_verified: 0, solver_failed: 0 },
    prescreen_pass_rate: 0.75,
    elapsed_s: 1,
    best: { row: { index: 3, f0: 0.69183 }, on_edge: ['k_i_1=min'] },
    chapter3: {
      assumptions: [{ field: 'subproblem.gamma0_s', symbol: 'γ0', value: '1e-2', unit: 's', source: 'not in the seed; why' }],
      edge: { on_edge: ['k_i_1=min'], extensions: [], message: 'The best point is on the grid edge (k_i_1=min).' },
      rank_correlations: [{ column: 'rho_sim_rad', plant: 'rotor', n: 6, crashed: 1, spearman: 0.51234 }],
      plant_check: { maneuver: 'flip3-b2', mismatches: [{ field: 'plant.flip_axis', grid: '[1, 0, 0]', maneuver: '[0, 1, 0]' }], forced: true, message: 'does not match: plant.flip_axis' },
      extension: null,
    },
  } as unknown as import('../src/state/sweep').SweepSummary;

  it('shows the server’s messages, values and sources as sent', () => {
    const c = chapter3Lines(summary);
    expect(c.best).toContain('0.6918');
    expect(c.best).toContain("on the grid's edge (k_i_1=min)");
    expect(c.edge).toBe('The best point is on the grid edge (k_i_1=min).');
    expect(c.plant).toMatch(/^FORCED: does not match: plant\.flip_axis/);
    expect(c.correlations[0]).toContain('rotor plant');
    expect(c.correlations[0]).toContain('0.512');
    expect(c.correlations[0]).toContain('6 optimal points (1 crashed)');
    expect(c.assumptions).toEqual([['subproblem.gamma0_s', 'γ0', '1e-2 s', 'not in the seed; why']]);
    expect(c.extension).toEqual([]);
  });

  it('says when the best point is interior and nothing was checked', () => {
    const s = { ...summary, best: { row: { index: 3, f0: 0.5 }, on_edge: [] }, chapter3: { ...summary.chapter3, edge: null, plant_check: null } };
    const c = chapter3Lines(s as unknown as typeof summary);
    expect(c.best).toContain('inside the grid');
    expect(c.edge).toBeNull();
    expect(c.plant).toContain('not checked');
  });
});
