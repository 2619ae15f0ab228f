// The live certificate state: latest wins, one request in flight, stale
// answers dropped, initial conditions from the run, the badge's text and
// the plots' bound curves.
import { describe, expect, it } from 'vitest';
import { CertifyClient, badgeModel, initialFromRun, maneuverWindows } from '../src/state/certify';
import type { CertifyBody, CertifyReport } from '../src/api/certify';
import type { CompactRun, RunConfig } from '../src/api/types';
import { boundTable } from '../src/views/results';
import { PLOTS } from '../src/plots/defs';

const cfg = (seed: number): RunConfig => ({
  schema_version: 2,
  vehicle: 'crazyflie2',
  seed,
  maneuver: { name: 'f', segments: [{ axis: [1, 0, 0], theta_g_rad: [2, 2, 2], omega_max_rad_s: 20 }] },
});

function report(over: Partial<CertifyReport> = {}): CertifyReport {
  return {
    kind: 'bound',
    controller: 'linear',
    method: 'proposition_2_5',
    certified: true,
    e_omega0_rad_s: 1,
    theta0_rad: 0,
    maneuver_start_s: 0.5,
    maneuver_index: 0,
    t0_s: 0.5,
    horizon_s: 1,
    worst_segment: 0,
    decay_rate_per_s: 11.5,
    overshoot: 1.3,
    rho_bound_rad: 0.11,
    attitude_bound_rad: 0.11,
    binding_block: null,
    margin: null,
    segments: [],
    envelope: { label: 'bound (Prop. 2.5)', t_s: [0.5, 1.0, 1.5], e_omega_bound_rad_s: [1.3, 0.5, 0.2], attitude_bound_rad: [0, 0.05, 0.08] },
    ...over,
  };
}

/** A fetcher whose answers the test releases by hand. */
function manual() {
  const calls: { body: CertifyBody; signal: AbortSignal; resolve: (r: CertifyReport) => void; reject: (e: unknown) => void }[] = [];
  const fetcher = (body: CertifyBody, signal: AbortSignal) =>
    new Promise<CertifyReport>((resolve, reject) => calls.push({ body, signal, resolve, reject }));
  return { calls, fetcher };
}

const tick = () => new Promise((r) => setTimeout(r, 0));

describe('CertifyClient', () => {
  it('sends at once, collapses edits while in flight into the latest, drops stale answers', async () => {
    const { calls, fetcher } = manual();
    const shown: number[] = [];
    const c = new CertifyClient(fetcher, { result: (_r, i) => shown.push(i.config.seed ?? -1), error: () => {} });
    c.request(cfg(1));
    expect(calls).toHaveLength(1);
    c.request(cfg(2));
    c.request(cfg(3));
    expect(calls).toHaveLength(1); // one in flight
    calls[0]!.resolve(report());
    await tick();
    // The answer to seed 1 is stale (seed 3 is the latest): not shown; seed 3 is sent, seed 2 never.
    expect(shown).toEqual([]);
    expect(calls).toHaveLength(2);
    expect(calls[1]!.body.config.seed).toBe(3);
    calls[1]!.resolve(report());
    await tick();
    expect(shown).toEqual([3]);
    expect(c.shown).toBe(c.latest);
  });

  it('an error answers the latest request too; an older error is dropped', async () => {
    const { calls, fetcher } = manual();
    const errors: number[] = [];
    const shown: number[] = [];
    const c = new CertifyClient(fetcher, { result: (_r, i) => shown.push(i.seq), error: (_e, seq) => errors.push(seq) });
    c.request(cfg(1));
    c.request(cfg(2));
    calls[0]!.reject({ status: 422, code: 'invalid_field', message: 'x' });
    await tick();
    expect(errors).toEqual([]);
    calls[1]!.reject({ status: 422, code: 'invalid_field', message: 'y' });
    await tick();
    expect(errors).toEqual([c.latest]);
    expect(shown).toEqual([]);
  });

  it('sends the initial conditions of the latest run and asks again when they change', async () => {
    const { calls, fetcher } = manual();
    const c = new CertifyClient(fetcher, { result: () => {}, error: () => {} });
    c.request(cfg(1));
    expect(calls[0]!.body.e0_rad_s).toBeUndefined();
    calls[0]!.resolve(report());
    await tick();
    c.setInitial({ t0_s: 0.5, e0_rad_s: 0.2, theta0_rad: 0.01 });
    expect(calls).toHaveLength(2);
    expect(calls[1]!.body).toMatchObject({ t0_s: 0.5, e0_rad_s: 0.2, theta0_rad: 0.01 });
    calls[1]!.resolve(report());
    await tick();
    c.setInitial({ t0_s: 0.5, e0_rad_s: 0.2, theta0_rad: 0.01 }); // same values: no request
    expect(calls).toHaveLength(2);
  });

  it('shows the answer for the latest edit at once when a newer run only moved the initial conditions', async () => {
    const { calls, fetcher } = manual();
    const shown: number[] = [];
    const c = new CertifyClient(fetcher, { result: (_r, info) => shown.push(info.seq), error: () => {} });
    c.setInitial({ t0_s: 0.5, e0_rad_s: 0.2, theta0_rad: 0.01 });
    c.request(cfg(1));
    c.setInitial({ t0_s: 0.6, e0_rad_s: 3, theta0_rad: 0.2 }); // the edit's run arrived meanwhile
    expect(calls).toHaveLength(1);
    calls[0]!.resolve(report());
    await tick();
    expect(shown).toEqual([1]); // not held back for the refresh
    expect(calls).toHaveLength(2);
    expect(calls[1]!.body).toMatchObject({ t0_s: 0.6, e0_rad_s: 3 });
    calls[1]!.resolve(report());
    await tick();
    expect(shown).toEqual([1, 2]);
    // A newer edit still drops the answer for the older one.
    c.request(cfg(2));
    c.request(cfg(3));
    calls[2]!.resolve(report());
    await tick();
    expect(shown).toEqual([1, 2]);
    expect(calls).toHaveLength(4);
    expect(calls[3]!.body.config.seed).toBe(3);
    calls[3]!.resolve(report());
    await tick();
    expect(shown).toEqual([1, 2, c.latest]);
  });

  it("sends t0 only for the configuration the run flew (an edit may retime the maneuver)", async () => {
    const { calls, fetcher } = manual();
    const c = new CertifyClient(fetcher, { result: () => {}, error: () => {} });
    const start = { t0_s: 0.5, e0_rad_s: 0.01, theta0_rad: 0.001 };
    c.setInitial({ t0_s: 0.58, e0_rad_s: 5, theta0_rad: 0.3 }, { config: cfg(1), start });
    c.request(cfg(1));
    expect(calls[0]!.body).toMatchObject({ t0_s: 0.58, e0_rad_s: 5, theta0_rad: 0.3 });
    calls[0]!.resolve(report());
    await tick();
    c.request(cfg(2)); // not yet flown: the maneuver-start values, no t0
    expect(calls[1]!.body.t0_s).toBeUndefined();
    expect(calls[1]!.body).toMatchObject({ e0_rad_s: 0.01, theta0_rad: 0.001 });
    calls[1]!.resolve(report());
    await tick();
    c.setInitial({ t0_s: 0.61, e0_rad_s: 4, theta0_rad: 0.2 }, { config: cfg(2), start }); // its run arrived
    expect(calls[2]!.body).toMatchObject({ t0_s: 0.61, e0_rad_s: 4 });
  });

  it("says while the latest edit's verdict is on its way", async () => {
    const { calls, fetcher } = manual();
    const c = new CertifyClient(fetcher, { result: () => {}, error: () => {} });
    expect(c.verdictPending).toBe(false);
    c.request(cfg(1));
    expect(c.verdictPending).toBe(true);
    calls[0]!.resolve(report());
    await tick();
    expect(c.verdictPending).toBe(false);
    c.setInitial({ t0_s: 0.6, e0_rad_s: 3, theta0_rad: 0.2 }); // a refresh of the curves only
    expect(calls).toHaveLength(2);
    expect(c.verdictPending).toBe(false);
    c.request(cfg(2)); // pending behind the refresh
    expect(c.verdictPending).toBe(true);
    calls[1]!.reject(new Error('boom'));
    await tick();
    calls[2]!.resolve(report());
    await tick();
    expect(c.verdictPending).toBe(false);
  });

  it('with a delay, a burst of edits is one request', async () => {
    const { calls, fetcher } = manual();
    const c = new CertifyClient(fetcher, { result: () => {}, error: () => {} }, 5);
    c.request(cfg(1));
    c.request(cfg(2));
    c.request(cfg(3));
    expect(calls).toHaveLength(0);
    await new Promise((r) => setTimeout(r, 20));
    expect(calls.map((x) => x.body.config.seed)).toEqual([3]);
  });
});

describe('initialFromRun', () => {
  const run = {
    phases: [
      { phase: 'climb', maneuver_index: 0, start_s: 0.2, end_s: 0.5 },
      { phase: 'maneuver', maneuver_index: 0, start_s: 0.5, end_s: 1.0 },
      { phase: 'dr1', maneuver_index: 0, start_s: 1.0, end_s: 1.25 },
      { phase: 'dr2', maneuver_index: 0, start_s: 1.25, end_s: 2.0 },
      { phase: 'maneuver', maneuver_index: 1, start_s: 2.0, end_s: 2.5 },
      { phase: 'dr1', maneuver_index: 1, start_s: 2.5, end_s: 2.75 },
    ],
    columns: {
      t_s: [0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.25, 2.5, 2.75],
      // the largest |e_ω| overall (9, in DR-2) is outside every maneuver window
      e_omega_norm_rad_s: [0, 0.1, 0.3, 2, 1, 9, 0.5, 0.2, 4, 0.7, 5],
      attitude_error_rad: [0, 0.01, 0.02, 0.5, 0.3, 0.1, 0.05, 0.03, 0.6, 0.2, 0.1],
    },
  } as unknown as CompactRun;

  it('maneuver windows run from each maneuver start to the end of its DR-1', () => {
    expect(maneuverWindows(run)).toEqual([
      [0.5, 1.25],
      [2.0, 2.75],
    ]);
  });

  it('start: |e_ω| and Θ at the first sample of the first maneuver', () => {
    expect(initialFromRun(run)).toEqual({ t0_s: 0.5, e0_rad_s: 0.3, theta0_rad: 0.02 });
    expect(initialFromRun(null)).toBeNull();
    expect(initialFromRun({ ...run, phases: [] })).toBeNull();
  });

  it('peak: the largest |e_ω| inside a maneuver window (window ends excluded)', () => {
    expect(initialFromRun(run, { mode: 'peak' })).toEqual({ t0_s: 2.25, e0_rad_s: 4, theta0_rad: 0.6 });
  });

  it('cursor: the sample at the cursor inside a window, else the first maneuver start', () => {
    expect(initialFromRun(run, { mode: 'cursor', t_s: 0.7 })).toEqual({ t0_s: 0.75, e0_rad_s: 2, theta0_rad: 0.5 });
    expect(initialFromRun(run, { mode: 'cursor', t_s: 2.5 })).toEqual({ t0_s: 2.5, e0_rad_s: 0.7, theta0_rad: 0.2 });
    expect(initialFromRun(run, { mode: 'cursor', t_s: 1.5 })).toEqual({ t0_s: 0.5, e0_rad_s: 0.3, theta0_rad: 0.02 });
    expect(initialFromRun(run, { mode: 'cursor', t_s: NaN })).toEqual({ t0_s: 0.5, e0_rad_s: 0.3, theta0_rad: 0.02 });
  });
});

describe('badgeModel', () => {
  it('certified: decay rate and ρ_bound', () => {
    const m = badgeModel(report());
    expect(m.state).toBe('certified');
    expect(m.title).toBe('certified (Prop. 2.5)');
    expect(m.details.join(' ')).toContain('11.5 1/s');
    expect(m.details.join(' ')).toContain('ρ_bound (3.2) 0.11 rad');
    expect(m.details.join(' ')).toContain('curves from t0 = 0.5 s: |e_ω(t0)| = 1 rad/s');
    const later = badgeModel(report({ maneuver_index: 2, t0_s: 4.25, e_omega0_rad_s: 0.75 }));
    expect(later.details.join(' ')).toContain('curves from t0 = 4.25 s (maneuver 3): |e_ω(t0)| = 0.75 rad/s');
    expect(badgeModel(report({ envelope: null })).details.join(' ')).not.toContain('curves from');
    expect(m.curves).toBe(true);
    expect(badgeModel(report({ method: 'hull_4_26_4_27', envelope: null, margin: 0.2 })).curves).toBe(false);
  });
  it('not certified: the failing block and its margin', () => {
    const m = badgeModel(report({ certified: false, binding_block: 'A_e2-B_e', margin: -0.031, decay_rate_per_s: null, envelope: null }));
    expect(m.state).toBe('not-certified');
    expect(m.title).toContain('not certified');
    expect(m.details).toEqual(['block A_e2-B_e fails', 'margin t = -0.031']);
  });
  it('no certificate for the geometric controller', () => {
    const m = badgeModel(report({ controller: 'geometric', method: null, certified: null, reason: 'no certificate for this controller: …' }));
    expect(m.state).toBe('none');
    expect(m.title).toBe('no certificate for this controller');
  });
});

describe('boundTable', () => {
  it('draws the server curve only when certified, scaled for the plot', () => {
    const e = PLOTS.find((p) => p.id === 'e_omega')!;
    const th = PLOTS.find((p) => p.id === 'theta')!;
    expect(boundTable(e, report())).toEqual({ x: [0.5, 1.0, 1.5], ys: [[1.3, 0.5, 0.2]] });
    expect(boundTable(th, report())!.ys[0]![1]).toBeCloseTo((0.05 * 180) / Math.PI, 12);
    expect(boundTable(e, report({ certified: false }))).toBeNull();
    expect(boundTable(PLOTS.find((p) => p.id === 'flip')!, report())).toBeNull();
    expect(e.bound!.label).toContain('bound (Prop. 2.5)');
  });
});
