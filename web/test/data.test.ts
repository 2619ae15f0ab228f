import { describe, expect, it } from 'vitest';
import { alignTables, column, evenTimes, flagSpans, fromFullRun, indexAt, mergeTables, minMaxIndices, phaseBands, pick, valueAt } from '../src/plots/data';
import type { CompactRun, FullRun } from '../src/api/types';
import { STEPS, logFloor, sliderToValue, tidy, valueToSlider } from '../src/ui/scale';
import { absJoints, axisId, dragSegment, handlesFor, speedColumn } from '../src/views/profile';
import { matchField } from '../src/ui/fields';
import { fullGains, gainValue, setGain } from '../src/views/gains';
import { METRIC_ROWS, metricChange, metricLabel, showMetric } from '../src/views/results';
import { parsePresetFile } from '../src/views/presets';
import { lapseWindow } from '../src/views/view3d';
import { quatToThree, toThree } from '../src/three/coords';
import type { ControllerInfo, Metrics, ProfileSegment, RunConfig, SettingsCatalog } from '../src/api/types';

describe('table shaping', () => {
  it('merges tables on the union of x with gaps', () => {
    const d = mergeTables([
      { x: [0, 1, 2], ys: [[10, 11, 12]] },
      { x: [0.5, 1, 3], ys: [[20, 21, 23]] },
    ]);
    expect(d[0]).toEqual([0, 0.5, 1, 2, 3]);
    expect(d[1]).toEqual([10, null, 11, 12, null]);
    expect(d[2]).toEqual([null, 20, 21, null, 23]);
  });
  it('passes a single table through', () => {
    expect(mergeTables([{ x: [0, 1], ys: [[1, 2], [3, 4]] }])).toEqual([[0, 1], [1, 2], [3, 4]]);
  });
  it('decimates with min/max kept', () => {
    const n = 10000;
    const y = Array.from({ length: n }, (_, i) => (i === 4321 ? 100 : i === 7777 ? -100 : Math.sin(i / 50)));
    const idx = minMaxIndices([y], n, 500);
    expect(idx.length).toBeLessThanOrEqual(500);
    expect(idx[0]).toBe(0);
    expect(idx.at(-1)).toBe(n - 1);
    expect(idx).toContain(4321);
    expect(idx).toContain(7777);
    expect([...idx].sort((a, b) => a - b)).toEqual(idx);
    expect(pick(y, [4321])).toEqual([100]);
    expect(minMaxIndices([y.slice(0, 10)], 10, 500)).toHaveLength(10);
  });
  it('finds flag spans', () => {
    expect(flagSpans([0, 1, 2, 3, 4, 5], [0, 1, 1, 0, 1, 1])).toEqual([[1, 3], [4, 5]]);
    expect(flagSpans([0, 1], [0, 0])).toEqual([]);
  });
  it('skips hover in phase bands and labels DR phases', () => {
    const b = phaseBands([
      { phase: 'hover', maneuver_index: 0, start_s: 0, end_s: 0.2 },
      { phase: 'climb', maneuver_index: 0, start_s: 0.2, end_s: 0.5 },
      { phase: 'dr1', maneuver_index: 0, start_s: 1, end_s: 1.15 },
    ]);
    expect(b.map((x) => x.label)).toEqual(['climb', 'DR-1']);
  });
  it('looks up and interpolates by time', () => {
    const t = [0, 1, 2, 3];
    expect(indexAt(t, -1)).toBe(0);
    expect(indexAt(t, 1.5)).toBe(1);
    expect(indexAt(t, 9)).toBe(3);
    expect(valueAt(t, [0, 10, 20, 30], 1.25)).toBeCloseTo(12.5);
    expect(evenTimes(0, 1, 5)).toEqual([0, 0.25, 0.5, 0.75, 1]);
  });
  it('turns the full Run into named columns', () => {
    const three = [[1], [2], [3]];
    const run = {
      schema_version: 1, kind: 'simulation', exit: 'completed', crash: null, telemetry_rate_hz: 500, phases: [], warnings: [],
      metrics: {} as Metrics,
      telemetry: {
        t_s: [0], pos_world_m: three, vel_world_m_s: three, q_world_from_body: [[1], [0], [0], [0]], omega_body_rad_s: [[4], [5], [6]],
        gyro_body_rad_s: three, omega_d_body_rad_s: [[7], [8], [9]], e_omega_norm_rad_s: [0.5], flip_angle_rad: [0.1], attitude_error_rad: [0],
        torque_cmd_body_nm: three, torque_applied_body_nm: three, thrust_cmd_n: [0.3], thrust_applied_n: [0.3],
        rotor_thrust_n: [[1], [2], [3], [4]], rotor_saturated: [[0], [1], [0], [0]], phase: [2],
      },
    } as FullRun;
    const c = fromFullRun(run);
    expect(c.columns.omega_b2_rad_s).toEqual([5]);
    expect(c.columns.omega_d_b3_rad_s).toEqual([9]);
    expect(c.columns.pos_n3_m).toEqual([3]);
    expect(c.columns.rotor2_saturated).toEqual([1]);
    expect(c.columns.q0).toEqual([1]);
    expect(column(c, 'missing_column')).toEqual([0]);
  });
});

describe('sliders', () => {
  it('maps log sliders across decades and back', () => {
    expect(sliderToValue(0, 0, 1, true)).toBeCloseTo(1e-4);
    expect(sliderToValue(STEPS, 0, 1, true)).toBeCloseTo(1);
    expect(sliderToValue(STEPS / 2, 0, 1, true)).toBeCloseTo(1e-2);
    for (const v of [3e-4, 3.3e-3, 0.2]) expect(sliderToValue(valueToSlider(v, 0, 1, true), 0, 1, true) / v).toBeCloseTo(1, 1);
    expect(logFloor(0.1, 200)).toBe(0.1);
  });
  it('maps linear sliders', () => {
    expect(sliderToValue(500, 0, 10, false)).toBe(5);
    expect(valueToSlider(2.5, 0, 10, false)).toBe(250);
    expect(tidy(0.0033139990001)).toBe(0.003314);
  });
});

describe('profile handles', () => {
  const seg: ProfileSegment = {
    start_s: 0, joints_s: [0.16, 0.61, 0.77], axis: [1, 0, 0], omega_max_rad_s: 25, theta_g_rad: [2, 11.25, 2],
    peak_accel_rad_s2: [234, 234], max_accel_rad_s2: 400,
  };
  const sub = { axis: [1, 0, 0] as [number, number, number], theta_g_rad: [2, 11.25, 2] as [number, number, number], omega_max_rad_s: 25 };
  it('places four handles per sub-rotation', () => {
    const hs = handlesFor([seg, { ...seg, start_s: 0.77, joints_s: [0.93, 1.38, 1.54] }]);
    expect(hs).toHaveLength(8);
    expect(hs[4]).toMatchObject({ segment: 1, kind: 'accel', t: 0.93 });
  });
  it('scales θ_g with the section duration read from the server', () => {
    expect(dragSegment(sub, seg, 'accel', 0.32, 0).theta_g_rad[0]).toBeCloseTo(4);
    expect(dragSegment(sub, seg, 'plateau-end', 0.16 + 0.9, 0).theta_g_rad[1]).toBeCloseTo(22.5);
    expect(dragSegment(sub, seg, 'decel', 0.61 + 0.08, 0).theta_g_rad[2]).toBeCloseTo(1);
    expect(dragSegment(sub, seg, 'height', 0, 30).omega_max_rad_s).toBe(30);
    expect(dragSegment(sub, seg, 'height', 0, -5).omega_max_rad_s).toBe(0.1);
    expect(dragSegment(sub, seg, 'accel', -1, 0).theta_g_rad[0]).toBeGreaterThan(0);
  });
  it('reads relative joints too', () => {
    absJoints({ ...seg, start_s: 1, joints_s: [0.16, 0.61, 0.77] }).forEach((x, i) => expect(x).toBeCloseTo([1.16, 1.61, 1.77][i]!));
    expect(absJoints({ ...seg, start_s: 1, joints_s: [1.16, 1.61, 1.77] })).toEqual([1.16, 1.61, 1.77]);
  });
  it('names axes', () => {
    expect(axisId([2, 0, 0])).toBe('b1');
    expect(axisId([1, 1, 0])).toBe('45');
    expect(axisId([-1, 0, 0])).toBe('free');
    expect(speedColumn([[3], [4], [0]])).toEqual([5]);
  });
});

describe('gains', () => {
  const info: ControllerInfo = {
    kind: 'linear', label: 'Linear', role: 'aerobatic', equation: '(2.12)', gain_sets: [],
    gains: [
      { name: 'k_p', label: 'K_P', unit: '', len: 3, min: 0, max: 1, min_exclusive: false, integer: false, default: [1, 2, 3], log_scale: true, doc: '', equation: '' },
      { name: 'lambda_per_s', label: 'λ', unit: '', len: 1, min: 0, max: 5000, min_exclusive: true, integer: false, default: [120], log_scale: true, doc: '', equation: '' },
    ],
    options: [],
  };
  const cfg = { schema_version: 2, vehicle: 'crazyflie2', maneuver: { name: '', segments: [] } } as RunConfig;
  it('fills defaults and writes a complete controller', () => {
    expect(gainValue(cfg, info, info.gains[0]!)).toEqual([1, 2, 3]);
    expect(fullGains(cfg, info)).toEqual({ kind: 'linear', k_p: [1, 2, 3], lambda_per_s: 120 });
  });
  it('links roll and pitch', () => {
    const c = structuredClone(cfg);
    setGain(c, info, info.gains[0]!, 1, 9, true);
    expect(c.controller).toEqual({ kind: 'linear', k_p: [9, 9, 3], lambda_per_s: 120 });
    setGain(c, info, info.gains[0]!, 2, 7, true);
    expect(c.controller!.k_p).toEqual([9, 9, 7]);
    setGain(c, info, info.gains[0]!, 0, 1, false);
    expect(c.controller!.k_p).toEqual([1, 9, 7]);
  });
  it('keeps settings the catalogue does not list when a gain is edited', () => {
    const c = structuredClone(cfg);
    c.controller = { kind: 'linear', k_p: [1, 2, 3], lambda_per_s: 120, differentiator: 'levant', axes: 'all' };
    setGain(c, info, info.gains[1]!, 0, 80, false);
    expect(c.controller).toEqual({ kind: 'linear', k_p: [1, 2, 3], lambda_per_s: 80, differentiator: 'levant', axes: 'all' });
    // Another controller's settings are not carried over.
    expect(fullGains(c, { ...info, kind: 'backstepping' })).toEqual({ kind: 'backstepping', k_p: [1, 2, 3], lambda_per_s: 80 });
  });
  it('puts regular gains under `regular`', () => {
    const c = structuredClone(cfg);
    setGain(c, { ...info, kind: 'regular', role: 'regular' }, info.gains[1]!, 0, 5, false);
    expect(c.regular).toEqual({ k_p: [1, 2, 3], lambda_per_s: 5 });
  });
  it('matches server error fields to controls', () => {
    const paths = ['controller.k_p[0]', 'controller.k_p[1]', 'maneuver.segments[0].omega_max_rad_s'];
    expect(matchField('controller.k_p[1]', paths)).toBe('controller.k_p[1]');
    expect(matchField('maneuver.segments[0].omega_max_rad_s', paths)).toBe('maneuver.segments[0].omega_max_rad_s');
    expect(matchField('controller.k_p', paths)).toBeDefined();
    expect(matchField('plant.physics_dt_s', paths)).toBeUndefined();
    expect(matchField('patch.maneuver.segments[0].omega_max_rad_s', paths)).toBe('maneuver.segments[0].omega_max_rad_s');
    expect(matchField('config.controller.k_p[0]', paths)).toBe('controller.k_p[0]');
  });
});

describe('metrics', () => {
  const m = (rho: number, crashed = false) => ({ rho_rad: rho, crashed, maneuvers: [], motor_saturated_s: [0, 0, 0, 0] }) as unknown as Metrics;
  const rho = METRIC_ROWS.find((r) => r.key === 'rho')!;
  const crash = METRIC_ROWS.find((r) => r.key === 'crash')!;
  it('shows the change from the previous run', () => {
    expect(metricChange(rho, m(2), m(1))).toEqual({ text: '-1 (-50.0 %)', cls: 'better' });
    expect(metricChange(rho, m(1), m(2)).cls).toBe('worse');
    expect(metricChange(rho, m(1), m(1)).text).toBe('=');
    expect(metricChange(rho, null, m(1)).text).toBe('');
    expect(metricChange(crash, m(1), m(1, true))).toEqual({ text: 'now crashes', cls: 'worse' });
    expect(showMetric(true)).toBe('yes');
    expect(showMetric(null)).toBe('never');
  });
  it('shows the time saturated per axis, one row per axis of Metrics.axis_saturated_s', () => {
    const run = { ...m(1), axis_saturated_s: [0.5, 0.25, 0, 0.125] } as Metrics;
    const rows = [0, 1, 2, 3].map((i) => METRIC_ROWS.find((r) => r.key === `sat_axis_${i}`)!);
    expect(rows.map((r) => r.get(run))).toEqual([0.5, 0.25, 0, 0.125]);
    expect(rows.map((r) => r.unit)).toEqual(['s', 's', 's', 's']);
    expect(metricChange(rows[1]!, run, { ...run, axis_saturated_s: [0.5, 0.5, 0, 0.125] }).cls).toBe('worse');
  });
  it('names the ρ window in the ρ rows, with the catalogue label', () => {
    const setting = { name: 'rho_window', label: 'ρ window', unit: '', type: 'choice', doc: '', equation: '', len: 1, default: 'maneuver',
      options: [{ value: 'maneuver', label: 'maneuver', doc: '' }, { value: 'maneuver_dr1', label: 'maneuver + DR-1', doc: '' }] };
    const cat = { sections: [{ key: 'metrics', label: 'Figures of merit', settings: [setting] }] } as unknown as SettingsCatalog;
    const run = { ...m(1), rho_window: 'maneuver_dr1' } as Metrics;
    expect(metricLabel(rho, run, cat)).toBe('ρ = ∫|e_ω| dt (2.75), over maneuver + DR-1');
    expect(metricLabel(rho, { ...run, rho_window: 'maneuver' }, cat)).toBe('ρ = ∫|e_ω| dt (2.75), over maneuver');
    // Without the catalogue the window's value itself.
    expect(metricLabel(rho, run, null)).toBe('ρ = ∫|e_ω| dt (2.75), over maneuver_dr1');
    expect(metricLabel(crash, run, cat)).toBe(crash.label);
  });
});

describe('preset files and 3D helpers', () => {
  it('parses exported files and bare configs', () => {
    const config = { schema_version: 2, vehicle: 'crazyflie2', maneuver: { name: 'x', segments: [] }, title: 'T' };
    expect(parsePresetFile(JSON.stringify({ aerobat_preset: 1, title: 'A', description: '', config, forked_from: null })).title).toBe('A');
    expect(parsePresetFile(JSON.stringify(config)).title).toBe('T');
    expect(() => parsePresetFile('{"x": 1}')).toThrow(/not an Aerobat preset/);
  });
  it('takes the time-lapse window from the phases', () => {
    expect(lapseWindow([{ phase: 'climb', start_s: 0, end_s: 1 }, { phase: 'maneuver', start_s: 1, end_s: 2 }, { phase: 'dr1', start_s: 2, end_s: 2.2 }])).toEqual([1, 2.2]);
    expect(lapseWindow([])).toBeNull();
  });
  it('maps N (n3 up) to three.js (y up) as a proper rotation', () => {
    expect(toThree(1, 2, 3)).toEqual([1, 3, -2]);
    // 90° about n3 (yaw) becomes 90° about three.js y.
    const s = Math.SQRT1_2;
    expect(quatToThree(s, 0, 0, s)).toEqual([0, s, -0, s]);
  });
});

export type { CompactRun };

describe('alignTables', () => {
  it('interpolates overlays onto the first table and appends their longer tail', () => {
    const d = alignTables([
      { x: [0, 1, 2], ys: [[10, 11, 12]] },
      { x: [0.5, 1.5, 3], ys: [[0, 10, 40]] },
    ]);
    expect(d[0]).toEqual([0, 1, 2, 3]);
    expect(d[1]).toEqual([10, 11, 12, null]);
    expect(d[2]).toEqual([null, 5, 20, 40]);
  });
  it('passes one table through', () => {
    expect(alignTables([{ x: [0, 1], ys: [[1, 2]] }])).toEqual([[0, 1], [1, 2]]);
  });
});
