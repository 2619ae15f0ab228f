// The run-settings forms take every range, default, unit and option from the
// catalogue (GET /api/settings); switching the actuator writes its defaults.
import { describe, expect, it } from 'vitest';
import type { NumberSpec } from '../src/state/settings';
import {
  actuatorDefaults,
  actuatorKind,
  readActuator,
  sectionSettings,
  setActuatorKind,
  settingForm,
  withComponent,
  writeActuator,
  writeSetting,
} from '../src/state/settings';
import { optionValue, setOption } from '../src/views/gains';
import { defaultSubRotation } from '../src/views/maneuver';
import type { ControllerInfo, RunConfig, Setting, SettingsCatalog } from '../src/api/types';

type RealSetting = Extract<Setting, { type: 'real' }>;
const real = (name: string, o: Partial<RealSetting>): RealSetting => ({
  name, label: name, unit: '', type: 'real', doc: '', equation: '', len: 1, default: 0, shape: [], min: 0, max: 1, min_exclusive: false, log_scale: false, ...o,
});

/** A catalogue in the shape GET /api/settings answers, with values unlike the old hand-written ones. */
const cat: SettingsCatalog = {
  sections: [
    {
      key: 'plant', label: 'Plant', settings: [
        { name: 'actuator', label: 'actuator truth model', unit: '', type: 'choice', doc: '', equation: '', len: 1, default: 'rotor',
          options: [{ value: 'ideal', label: 'ideal', doc: 'as commanded' }, { value: 'lti', label: 'LTI lag', doc: '(4.15)' }, { value: 'ltv4', label: 'LTV', doc: '' }, { value: 'rotor', label: 'rotor level', doc: '' }] },
        real('gravity_m_s2', { label: 'gravity g', unit: 'm/s^2', min: 0, max: 30, default: 9.8, doc: 'gravitational acceleration' }),
        real('physics_dt_s', { label: 'physics step', unit: 's', min: 1e-5, max: 0.01, log_scale: true, default: 5e-4 }),
      ],
    },
    {
      key: 'sensors', label: 'Sensors', settings: [
        { name: 'mode', label: 'sensors', unit: '', type: 'choice', doc: '', equation: '', len: 1, default: 'real',
          options: [{ value: 'ideal', label: 'ideal', doc: 'truth' }, { value: 'real', label: 'realistic', doc: 'noise' }] },
        { name: 'position_fix', label: 'horizontal position fix', unit: '', type: 'flag', doc: '', equation: '', len: 1, default: true },
      ],
    },
    {
      key: 'flight', label: 'Flight plan', settings: [
        { name: 'consecutive', label: 'maneuvers in a row', unit: '', type: 'integer', doc: '', equation: '', len: 1, default: 1, min: 1, max: 100 },
        real('start_altitude_m', { label: 'start altitude', unit: 'm', min: 0.05, max: 1000, default: 2 }),
      ],
    },
    { key: 'sim', label: 'Loop rates', settings: [real('control_rate_hz', { unit: 'Hz', min: 0, max: 1e5, min_exclusive: true, log_scale: true, default: 500 })] },
  ],
  actuators: [
    { kind: 'ideal', label: 'ideal', doc: '', settings: [] },
    { kind: 'lti', label: 'LTI', doc: '', settings: [
      real('a_per_s', { label: 'A', unit: '1/s', shape: [3], len: 3, min: 0, max: 1e4, min_exclusive: true, log_scale: true, default: [41, 42, 43] }),
      real('b_per_s', { label: 'B', unit: '1/s', shape: [3], len: 3, min: 0, max: 1e4, min_exclusive: true, log_scale: true, default: [44, 45, 46] }),
    ] },
    { kind: 'ltv4', label: 'LTV', doc: '', settings: [
      real('theta', { label: 'θ', shape: [3, 6], len: 18, min: -1e4, max: 1e4, default: [[1, 2, 3, 4, 5, 6], [7, 8, 9, 10, 11, 12], [13, 14, 15, 16, 17, 18]] }),
    ] },
    { kind: 'rotor', label: 'rotor level', doc: '', settings: [] },
  ],
  compare: { max_runs: 20, max_controllers: 6, max_simulated_s: 1200, plants: ['ideal', 'lti', 'ltv4', 'rotor'], sensors: ['ideal', 'real'], max_randomize: 200, max_flights: 6000, uncertainty_sets: ['crazyflie-typical'] },
  reproduce: { max_runs: 20, default_runs: 3 },
  vehicle: [],
  run: [{ name: 'seed', label: 'random seed', unit: '', type: 'integer', doc: '', equation: '', len: 1, default: 0, min: 0, max: 2 ** 53 }],
  sub_rotation: [
    real('axis', { shape: [3], len: 3, min: -1e9, max: 1e9, default: [0, 1, 0] }),
    real('theta_g_rad', { unit: 'rad', shape: [3], len: 3, min: 0, max: 40, default: [1.5, 3, 1.5] }),
    real('omega_max_rad_s', { unit: 'rad/s', min: 0.5, max: 150, default: 31 }),
  ],
};

const base = (): RunConfig => ({ schema_version: 2, vehicle: 'crazyflie2', maneuver: { name: 'flip', segments: [] } });
const setting = (key: 'plant' | 'sensors' | 'flight' | 'sim', name: string): Setting => {
  const s = sectionSettings(cat, key).find((x) => x.name === name);
  if (!s) throw new Error(`${key}.${name} not in the catalogue`);
  return s;
};
const num = (s: Setting, path: string, v?: number | number[]): NumberSpec[] => settingForm(s, path, v).fields as NumberSpec[];

describe('settings forms', () => {
  it('take a setting’s range, unit, label, doc and default from the catalogue', () => {
    const [g] = num(setting('plant', 'gravity_m_s2'), 'plant.gravity_m_s2');
    expect(g).toMatchObject({ type: 'number', path: 'plant.gravity_m_s2', label: 'gravity g', unit: 'm/s^2', min: 0, max: 30, value: 9.8, integer: false, log: false });
    expect(g!.title).toContain('gravitational acceleration');
    expect(num(setting('plant', 'gravity_m_s2'), 'plant.gravity_m_s2', 3.7)[0]!.value).toBe(3.7);
    expect(num(setting('plant', 'physics_dt_s'), 'plant.physics_dt_s')[0]).toMatchObject({ log: true, min: 1e-5, max: 0.01 });
    expect(num(setting('sim', 'control_rate_hz'), 'sim.control_rate_hz')[0]).toMatchObject({ minExclusive: true, log: true });
  });
  it('flight.consecutive is an integer field up to the catalogue’s 100', () => {
    const [f] = num(setting('flight', 'consecutive'), 'flight.consecutive');
    expect(f).toMatchObject({ integer: true, min: 1, max: 100, value: 1 });
    const c = base();
    writeSetting(c, 'flight', 'consecutive', 100);
    expect(num(setting('flight', 'consecutive'), 'flight.consecutive', c.flight!.consecutive as number)[0]!.value).toBe(100);
    expect(num(setting('flight', 'start_altitude_m'), 'flight.start_altitude_m')[0]!.max).toBe(1000);
  });
  it('leaves the actuator kind out of the plant’s number fields', () => {
    expect(sectionSettings(cat, 'plant').map((s) => s.name)).toEqual(['gravity_m_s2', 'physics_dt_s']);
  });
  it('shows choices with their options and flags as flags', () => {
    const mode = cat.sections[1]!.settings[0]!;
    const f = settingForm(mode, 'sensors.mode', undefined).fields[0]!;
    expect(f).toMatchObject({ type: 'choice', value: 'real', options: [{ value: 'ideal', label: 'ideal', title: 'truth' }, { value: 'real', label: 'realistic', title: 'noise' }] });
    const odd = settingForm(mode, 'sensors.mode', 'lab').fields[0]!;
    expect(odd.type === 'choice' && odd.options.map((o) => o.value)).toEqual(['ideal', 'real', 'lab']);
    expect(settingForm(setting('sensors', 'position_fix'), 'sensors.position_fix', false).fields[0]).toMatchObject({ type: 'flag', value: false });
    expect(settingForm(setting('sensors', 'position_fix'), 'sensors.position_fix', undefined).fields[0]).toMatchObject({ type: 'flag', value: true });
  });
  it('switching the actuator kind writes that kind’s catalogue defaults', () => {
    const c = base();
    c.plant = { gravity_m_s2: 9.81 };
    expect(actuatorKind(c, cat)).toBe('rotor');
    setActuatorKind(c, cat, 'lti');
    expect(c.plant).toEqual({ gravity_m_s2: 9.81, actuator: { kind: 'lti', a_per_s: [41, 42, 43], b_per_s: [44, 45, 46] } });
    setActuatorKind(c, cat, 'ideal');
    expect(c.plant.actuator).toEqual({ kind: 'ideal' });
    setActuatorKind(c, cat, 'ltv4');
    expect(c.plant.actuator).toEqual(actuatorDefaults(cat, 'ltv4'));
    // The defaults are copies: editing the config leaves the catalogue alone.
    (c.plant.actuator as { theta: number[][] }).theta[0]![0] = 99;
    expect((cat.actuators[2]!.settings[0]!.default as number[][])[0]![0]).toBe(1);
  });
  it('edits one component of a vector or a matrix parameter', () => {
    const c = base();
    setActuatorKind(c, cat, 'lti');
    const a = cat.actuators[1]!.settings[0]!;
    const fields = num(a, 'plant.actuator.a_per_s', readActuator(c, 'a_per_s') as number[]);
    expect(fields.map((f) => f.path)).toEqual(['plant.actuator.a_per_s[0]', 'plant.actuator.a_per_s[1]', 'plant.actuator.a_per_s[2]']);
    expect(fields.map((f) => f.value)).toEqual([41, 42, 43]);
    expect(fields[0]).toMatchObject({ minExclusive: true, log: true, unit: '1/s' });
    writeActuator(c, cat, 'a_per_s', withComponent(a, readActuator(c, 'a_per_s'), 1, 7));
    expect(c.plant!.actuator).toEqual({ kind: 'lti', a_per_s: [41, 7, 43], b_per_s: [44, 45, 46] });
    const theta = cat.actuators[2]!.settings[0]!;
    const form = settingForm(theta, 'plant.actuator.theta', undefined);
    expect(form.grid).toEqual({ rows: 3, cols: 6 });
    expect(form.fields).toHaveLength(18);
    expect(form.fields[7]).toMatchObject({ path: 'plant.actuator.theta[1][1]', value: 8 });
    expect(withComponent(theta, undefined, 7, -1)).toEqual([[1, 2, 3, 4, 5, 6], [7, -1, 9, 10, 11, 12], [13, 14, 15, 16, 17, 18]]);
  });
  it('writes a parameter of a configuration that names only the kind with the other defaults', () => {
    const c = base();
    c.plant = { actuator: { kind: 'lti' } };
    writeActuator(c, cat, 'b_per_s', [1, 2, 3]);
    expect(c.plant.actuator).toEqual({ kind: 'lti', a_per_s: [41, 42, 43], b_per_s: [1, 2, 3] });
  });
});

describe('controller options', () => {
  const axes: Setting = {
    name: 'axes', label: 'axes', unit: '', type: 'choice', doc: '', equation: '', len: 1, default: 'flip',
    options: [{ value: 'flip', label: 'flip axis only', doc: '' }, { value: 'all', label: 'all axes', doc: '' }],
  };
  const info: ControllerInfo = {
    kind: 'lyapunov', label: 'Lyapunov', role: 'aerobatic', equation: '(5.18)', options: [axes], gain_sets: [],
    gains: [{ name: 'projection_n', label: 'n', unit: '', len: 1, min: 1, max: 50, min_exclusive: false, integer: true, default: [4], log_scale: false, doc: '', equation: '' }],
  };
  it('read the catalogue default, and are written with every gain', () => {
    const c = base();
    expect(optionValue(c, info, axes)).toBe('flip');
    setOption(c, info, axes, 'all');
    expect(c.controller).toEqual({ kind: 'lyapunov', projection_n: 4, axes: 'all' });
    expect(optionValue(c, info, axes)).toBe('all');
    // Another controller's option is not read as this one's.
    expect(optionValue({ ...c, controller: { kind: 'adaptive', axes: 'all' } }, info, axes)).toBe('flip');
  });
});

describe('maneuver editor settings', () => {
  it('adds the catalogue’s default sub-rotation, not one of its own', () => {
    expect(defaultSubRotation(cat)).toEqual({ axis: [0, 1, 0], theta_g_rad: [1.5, 3, 1.5], omega_max_rad_s: 31 });
    // A catalogue without a complete sub-rotation gives none (the button stays off).
    expect(defaultSubRotation({ ...cat, sub_rotation: cat.sub_rotation.slice(1) })).toBeNull();
  });
});
