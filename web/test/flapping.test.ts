// The flapping-wing view's state: the vehicle picker from both catalogues,
// controller / section / plan edits by the catalogue of GET /api/flapping
// (defaults written out from it, the server's error paths), the plots'
// columns with the clipped-drive spans named by the run's channels, the
// routes, and the latest-wins request client.
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import type { ControllerInfo, GainSpec, Setting, VehicleInfo } from '../src/api/types';
import type { FlapperConfig, FlapperRun, FlapperVehicleInfo, FlappingCatalogue } from '../src/api/flapping';
import {
  LatestClient,
  addSegment,
  controllerKind,
  flapperBands,
  flapperPlots,
  fmtValue,
  fullController,
  moveSegment,
  parseChoice,
  readSection,
  readSegment,
  removeSegment,
  segmentPath,
  setControllerKind,
  setGain,
  sourceKind,
  startConfig,
  vehicleChoices,
  writeSection,
  writeSegment,
} from '../src/state/flapping';
import { parseRoute, routePath } from '../src/state/codec';
import { pickerTarget } from '../src/views/flapping';

type RealSetting = Extract<Setting, { type: 'real' }>;
const real = (name: string, o: Partial<RealSetting>): RealSetting => ({
  name, label: name, unit: '', type: 'real', doc: '', equation: '', len: 1, default: 0, shape: [], min: 0, max: 1, min_exclusive: false, log_scale: false, ...o,
});
const gain = (name: string, len: number, def: number[]): GainSpec => ({
  name, label: name, unit: 'N/m', len, min: 0, max: 1, min_exclusive: false, integer: false, default: def, log_scale: true, doc: '', equation: '(6.9)',
});
const ctl = (kind: string, gains: GainSpec[], options: Setting[] = []): ControllerInfo =>
  ({ kind, label: kind, role: 'flapping', equation: '(6.8)', gains, options }) as unknown as ControllerInfo;

const position = ctl('position', [gain('k1_nm', 3, [1e-5, 2e-5, 3e-6]), gain('kp_n_m', 3, [0.01, 0.01, 0.02])], [
  { name: 'yaw', label: 'desired yaw', unit: '', type: 'choice', doc: '', equation: '(6.12)', len: 1, default: 'measured', options: [{ value: 'measured', label: 'ψ_d = ψ', doc: '' }, { value: 'hold', label: 'hold', doc: '' }] },
]);
const altitude = ctl('altitude', [gain('k1_nm', 3, [1e-5, 2e-5, 3e-6]), gain('kp_n_m', 1, [0.0137])]);

const bee: FlapperVehicleInfo = {
  id: 'beeplus', name: 'Bee+ (four wings)', wings: 4, channels: ['wing 1', 'wing 2', 'wing 3', 'wing 4'],
  k_f_n_per_v: 1.4e-6, k_s_n_per_v: 2.5e-7, weight_n: 9.3e-4, lift_to_weight: 1.5,
  quantities: [], controllers: [position, altitude],
};

const cat: FlappingCatalogue = {
  vehicles: [bee],
  sections: [],
  segments: [
    { kind: 'takeoff', label: 'take-off', settings: [real('altitude_m', { default: 0.1 }), real('duration_s', { default: 1 })] },
    { kind: 'hover', label: 'hover', settings: [real('duration_s', { default: 2 })] },
    { kind: 'land', label: 'landing', settings: [real('duration_s', { default: 1 }), real('idle_s', { default: 0.5 })] },
    { kind: 'flip', label: 'flip attempt', settings: [real('climb_s', { default: 0.3 })] },
  ],
  rotation: [real('omega_max_rad_s', { default: 25 }), real('axis', { shape: [3], len: 3, default: [1, 0, 0] })],
  presets: [],
  certificate: 'Proposition 2.5 does not apply',
};

const base = (): FlapperConfig => ({ vehicle: 'beeplus', plan: { segments: [{ kind: 'hover', duration_s: 2 }] } });

describe('vehicle picker', () => {
  it('offers every quadrotor and flapping-wing robot of the two catalogues and tells them apart', () => {
    const quads = [{ id: 'crazyflie2', name: 'Crazyflie 2.0' }] as VehicleInfo[];
    const robobee = { ...bee, id: 'robobee', name: 'RoboBee', wings: 2 } as FlapperVehicleInfo;
    const c = vehicleChoices(quads, [robobee, bee]);
    expect(c.map((x) => x.value)).toEqual(['quadrotor:crazyflie2', 'flapping:robobee', 'flapping:beeplus']);
    expect(c.map((x) => x.family)).toEqual(['quadrotor', 'flapping', 'flapping']);
    expect(c[1]!.label).toBe('RoboBee');
    expect(parseChoice('flapping:beeplus')).toEqual({ family: 'flapping', id: 'beeplus' });
    expect(parseChoice('crazyflie2')).toEqual({ family: 'quadrotor', id: 'crazyflie2' });
    expect(parseChoice('')).toBeUndefined();
    expect(pickerTarget('flapping:beeplus')).toBe('/flapping/robot/beeplus');
    expect(pickerTarget('quadrotor:crazyflie2')).toBe('/?vehicle=crazyflie2');
  });

  it('routes /flapping, /flapping/<preset> and /flapping/robot/<id> and writes them back', () => {
    for (const p of ['/flapping', '/flapping/beeplus-position-hold', '/flapping/robot/robobee']) expect(routePath(parseRoute(p))).toBe(p);
    expect(parseRoute('/flapping/robot/')).toEqual({ kind: 'flapping' });
    expect(parseRoute('/flapping/bad id!')).toEqual({ kind: 'flapping' });
    expect(parseRoute('/l/triple-flip')).toEqual({ kind: 'library', id: 'triple-flip' });
  });

  it('starts a robot without a preset on take-off, hover and landing with the catalogue defaults', () => {
    const s = startConfig(cat, 'beeplus');
    expect(s.presetId).toBeNull();
    expect(s.config.plan.segments).toEqual([
      { kind: 'takeoff', altitude_m: 0.1, duration_s: 1 },
      { kind: 'hover', duration_s: 2 },
      { kind: 'land', duration_s: 1, idle_s: 0.5 },
    ]);
    const withPreset = { ...cat, presets: [{ id: 'p', title: 't', description: 'd', config: { ...base(), seed: 7 } }] };
    expect(startConfig(withPreset, 'beeplus')).toMatchObject({ presetId: 'p', config: { seed: 7 } });
  });
});

describe('quantities', () => {
  it('shows values in full (small numbers in exponent form, vectors by component)', () => {
    expect(fmtValue(9.5e-5)).toBe('9.500e-5');
    expect(fmtValue([1.599e-9, 1.509e-9])).toBe('1.599e-9, 1.509e-9');
    expect(fmtValue(0.033)).toBe('0.03300');
    expect(fmtValue('robobee')).toBe('robobee');
  });

  it('classes the catalogue source texts', () => {
    expect(sourceKind({ source: 'seed, Table 6.1' })).toBe('seed');
    expect(sourceKind({ source: 'assumed: piezo drive amplitude limit' })).toBe('assumed');
    expect(sourceKind({ source: 'estimate: d1, lift at mid-wing' })).toBe('estimate');
    expect(sourceKind({ source: 'Bee+ steers with amplitudes only (seed, Chapter 6.1.1)' })).toBe('seed');
    expect(sourceKind({ source: 'Chirarattananon et al. 2014 (VEHICLES.md)' })).toBe('literature');
  });
});

describe('controller edits', () => {
  it('an absent controller is the catalogue first (position); a gain edit writes every gain and option from the catalogue', () => {
    const c = base();
    expect(controllerKind(c, bee)).toBe('position');
    setGain(c, position, position.gains[1]!, 2, 0.05);
    expect(c.controller).toEqual({ kind: 'position', k1_nm: [1e-5, 2e-5, 3e-6], kp_n_m: [0.01, 0.01, 0.05], yaw: 'measured' });
    // A second edit keeps the first.
    setGain(c, position, position.gains[0]!, 0, 4e-5);
    expect(c.controller?.kp_n_m).toEqual([0.01, 0.01, 0.05]);
    expect(c.controller?.k1_nm).toEqual([4e-5, 2e-5, 3e-6]);
  });

  it('switching the kind writes that kind’s defaults; a one-component gain is a number', () => {
    const c = base();
    setGain(c, position, position.gains[1]!, 0, 0.3);
    setControllerKind(c, altitude);
    expect(c.controller).toEqual({ kind: 'altitude', k1_nm: [1e-5, 2e-5, 3e-6], kp_n_m: 0.0137 });
    setGain(c, altitude, altitude.gains[1]!, 0, 0.02);
    expect(c.controller?.kp_n_m).toBe(0.02);
    // A preset's extra members of the same kind are kept.
    const p: FlapperConfig = { ...base(), controller: { kind: 'altitude', kp_n_m: 0.01, kd_n_s_m: 0.001 } };
    expect(fullController(p, altitude)).toEqual({ kind: 'altitude', k1_nm: [1e-5, 2e-5, 3e-6], kp_n_m: 0.01, kd_n_s_m: 0.001 });
  });
});

describe('sections and plan', () => {
  it('reads and writes plant, plant.tether, sensors and sim by the catalogue key', () => {
    const c = base();
    expect(writeSection(c, 'plant.tether', 'enabled', true)).toBe(true);
    expect(writeSection(c, 'plant', 'gravity_m_s2', 9.81)).toBe(true);
    expect(writeSection(c, 'sensors', 'rate_hz', 250)).toBe(true);
    expect(c.plant).toEqual({ tether: { enabled: true }, gravity_m_s2: 9.81 });
    expect(readSection(c, 'plant.tether', 'enabled')).toBe(true);
    expect(readSection(c, 'sensors', 'rate_hz')).toBe(250);
    expect(readSection(c, 'sim', 'control_rate_hz')).toBeUndefined();
    expect(writeSection(c, 'vehicle', 'mass', 1)).toBe(false);
    expect(writeSection(c, 'plant.tether.x', 'a', 1)).toBe(false);
  });

  it('adds, edits, moves and removes segments; a flip carries the rotation defaults; paths as the server names them', () => {
    const c = base();
    addSegment(c, cat, 'flip');
    expect(c.plan.segments[1]).toEqual({ kind: 'flip', climb_s: 0.3, rotation: { omega_max_rad_s: 25, axis: [1, 0, 0] } });
    writeSegment(c, 1, 'omega_max_rad_s', 30, true);
    expect(readSegment(c, 1, 'omega_max_rad_s', true)).toBe(30);
    expect(readSegment(c, 1, 'axis', true)).toEqual([1, 0, 0]);
    writeSegment(c, 0, 'duration_s', 1.5);
    moveSegment(c, 1, -1);
    expect(c.plan.segments.map((s) => s.kind)).toEqual(['flip', 'hover']);
    moveSegment(c, 0, -1);
    expect(c.plan.segments.map((s) => s.kind)).toEqual(['flip', 'hover']);
    removeSegment(c, 0);
    expect(c.plan.segments).toEqual([{ kind: 'hover', duration_s: 1.5 }]);
    expect(segmentPath(5, 'omega_max_rad_s', true)).toBe('plan.segments[5].rotation.omega_max_rad_s');
    expect(segmentPath(0, 'duration_s')).toBe('plan.segments[0].duration_s');
  });
});

describe('plots', () => {
  const n = 6;
  const t = [0, 0.1, 0.2, 0.3, 0.4, 0.5];
  const cols = (k: number) => Array.from({ length: k }, (_, i) => t.map((x) => x + i));
  const run = {
    channels: ['left wing', 'right wing', 'stroke offset'],
    phases: [
      { phase: 'takeoff', label: 'take-off', start_s: 0, end_s: 0.2 },
      { phase: 'hover', label: 'hover', start_s: 0.2, end_s: 0.5 },
    ],
    telemetry: {
      t_s: t,
      pos_world_m: cols(3), pos_ref_m: cols(3), pos_measured_m: cols(3),
      euler_rad: cols(3), euler_d_rad: cols(3),
      thrust_cmd_n: t, thrust_applied_n: t,
      drive_v: cols(3),
      drive_clipped: [[0, 1, 1, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 1, 1]],
    },
  } as unknown as FlapperRun;

  it('names the drive series by the run’s channels and marks their clipped spans', () => {
    const plots = flapperPlots(run);
    expect(plots.map((p) => p.id)).toEqual(['pos_n1', 'pos_n2', 'pos_n3', 'euler', 'drive', 'thrust']);
    const drive = plots.find((p) => p.id === 'drive')!;
    expect(drive.series.map((s) => s.label)).toEqual(['left wing', 'right wing', 'stroke offset']);
    expect(drive.data.length).toBe(4);
    expect(drive.flags?.map((f) => f.spans)).toEqual([[[0.1, 0.3]], [], [[0.4, 0.5]]]);
    expect(drive.flags?.[0]!.label).toBe('left wing clipped');
    for (const p of plots) {
      expect(p.data.length).toBe(p.series.length + 1);
      for (const c of p.data) expect(c.length).toBe(n);
    }
  });

  it('plots positions in mm and angles in degrees against their references', () => {
    const plots = flapperPlots(run);
    const n2 = plots.find((p) => p.id === 'pos_n2')!;
    expect(n2.series.map((s) => s.label)).toEqual(['n2 measured', 'n2 (true)', 'n2 reference']);
    // The fixture's columns are t + component index: measured, true and reference are the same numbers here.
    expect(n2.data[2]![2]).toBeCloseTo((0.2 + 1) * 1e3);
    expect(n2.data[1]).toEqual(n2.data[2]);
    const e = plots.find((p) => p.id === 'euler')!;
    expect(e.series.map((s) => s.label)).toEqual(['roll', 'roll desired', 'pitch', 'pitch desired', 'yaw', 'yaw desired']);
    expect(e.data[3]![1]).toBeCloseTo(((0.1 + 1) * 180) / Math.PI);
    expect(flapperBands(run)).toEqual([{ phase: 'takeoff', label: 'take-off', start: 0, end: 0.2 }]);
  });
});

describe('LatestClient', () => {
  beforeEach(() => vi.useFakeTimers());
  afterEach(() => vi.useRealTimers());

  it('debounces edits, keeps one request in flight and hands on only the latest answer', async () => {
    const sent: number[] = [];
    const resolvers: ((v: string) => void)[] = [];
    const got: string[] = [];
    const busy: boolean[] = [];
    const client = new LatestClient<number, string>(
      (r) => {
        sent.push(r);
        return new Promise((res) => resolvers.push(res));
      },
      { result: (r) => got.push(r), error: () => got.push('error'), busy: (b) => busy.push(b) },
      100,
      () => 0,
    );
    client.request(1);
    client.request(2);
    await vi.advanceTimersByTimeAsync(99);
    expect(sent).toEqual([]);
    await vi.advanceTimersByTimeAsync(1);
    expect(sent).toEqual([2]);
    // Edits while 2 is in flight: one pending request, the newest.
    client.request(3);
    client.request(4);
    await vi.advanceTimersByTimeAsync(200);
    expect(sent).toEqual([2]);
    resolvers[0]!('answer 2');
    await vi.advanceTimersByTimeAsync(0);
    expect(got).toEqual([]);
    expect(client.dropped).toBe(1);
    expect(sent).toEqual([2, 4]);
    resolvers[1]!('answer 4');
    await vi.advanceTimersByTimeAsync(0);
    expect(got).toEqual(['answer 4']);
    expect(busy).toEqual([true, true, false]);
    // `immediate` skips the delay.
    client.request(5, true);
    expect(sent).toEqual([2, 4, 5]);
  });

  it('passes on the latest request’s error only', async () => {
    const errors: unknown[] = [];
    const client = new LatestClient<number, string>((r) => (r === 1 ? Promise.reject(new Error('bad')) : Promise.resolve('ok')), { result: () => undefined, error: (e) => errors.push(e), busy: () => undefined }, 0);
    client.request(1);
    await vi.advanceTimersByTimeAsync(0);
    expect(errors.length).toBe(1);
  });
});
